// Camera placements shared by the viewer, `krajina render` and the benchmarks, so they all see the same
// thing.
#pragma once

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"

namespace krajina {

// The default view: from above the southern part of the terrain, looking north across it, the horizon in the
// upper third of the image.
Camera defaultCamera(const Heightfield& field);

// The thesis's automatic camera (chapter 4): flies in circles over the terrain while rotating, so runs are
// repeatable. Frame `frame` of `frame_count`: two laps of a circle around the centre (radius 30% of the
// smaller extent), the heading swinging ±60° around the direction of travel, height following the terrain
// with a clearance of 2% of the extent. Deterministic: a pure function of its arguments.
Camera flightCamera(const Heightfield& field, int frame, int frame_count);

}  // namespace krajina
