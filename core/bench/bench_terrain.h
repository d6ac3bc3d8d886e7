// Shared by the benchmarks: the built-in landscape at 1025², or resampled bilinearly to another size (so
// large sizes need no minutes-long generation); cached per size for the whole benchmark run.
#pragma once

#include <map>
#include <utility>

#include "krajina/core/generator.h"
#include "krajina/core/heightfield.h"

namespace krajina::bench {

inline const Heightfield& terrain(int size) {
  static std::map<int, Heightfield> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  GeneratorOptions o;
  o.size = 1025;
  Heightfield base = std::move(generateTerrain(o).value());
  if (size == 1025) return cache.emplace(size, std::move(base)).first->second;
  const float scale = float(base.width() - 1) / float(size - 1);
  Heightfield f(size, size, base.spacing() * scale);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i)
      f.at(i, j) = base.sampleBilinear(float(i) * scale * base.spacing(), float(j) * scale * base.spacing());
  f.updateRange();
  return cache.emplace(size, std::move(f)).first->second;
}

}  // namespace krajina::bench
