// The bakes' timings of `krajina bench bake`, shared with `krajina lab` (table3, scaling).
#pragma once

#include <string>
#include <vector>

#include "krajina/core/heightfield.h"
#include "krajina/core/sun.h"

namespace krajina::app {

struct BakeTiming {
  std::string map;
  std::size_t bytes = 0;  // written per run
  double median_ms = 0, memcpy_ms = 0;
  double thesis_ms = 0;  // 0: the thesis did not measure it (or not at this size)
};
// Each bake with the default parameters, all threads, timed `repetitions` times (the slow ones fewer)
// alternately with a memcpy of the bytes it writes (into fresh memory for the maps built into fresh memory:
// the splat and colour maps); medians. The thesis's E5200 times on 1025² only.
std::vector<BakeTiming> measureBakeTimings(const Heightfield& field, int repetitions, const SunState& sun);

// The same landscape at another resolution: bilinear resampling of `base` (generating 4097² with erosion
// would take minutes; the bakes' cost does not depend on the relief, sky visibility's a little).
Heightfield resampledHeightfield(const Heightfield& base, int size);

}  // namespace krajina::app
