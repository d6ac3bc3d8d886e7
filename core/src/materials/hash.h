// Private: the integer hash behind the materials' noises (rules.cpp, layers.cpp).
#pragma once

#include <cstdint>

namespace krajina::materials {

// A well-mixed 32-bit hash of a lattice point and a seed (the final mix is Wellons's "lowbias32").
inline std::uint32_t hashLattice(std::uint32_t x, std::uint32_t z, std::uint32_t seed) {
  std::uint32_t h = x * 0x8da6b343u ^ z * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

}  // namespace krajina::materials
