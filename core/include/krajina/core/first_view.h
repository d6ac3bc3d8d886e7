// The first view of a terrain of any size (issue 16 item 1): where the camera starts and how thick the fog
// is, from the terrain's own statistics, so a 300 km DEM opens as well as the 10 km built-in map.
//
// The rule (firstView):
//  1. Relief: the map is cut into square cells, 16 along its longer side; a window of a quarter of the cells
//     per side (at least one) slides over them; the window whose heights span most (max − min) is the area of
//     most relief (ties: the window nearer the centre). The camera looks at its centre, at the middle of its
//     height span.
//  2. Distance: the window fills the frame's width (for a 16:9 frame and the 60° vertical field of view) with
//     a margin of 30 %: slant distance d = 1.3 · side / 2 / tan(horizontal half-angle), so height scales with
//     the area looked at, never with the map's altitude.
//  3. Direction: 8 compass headings × pitches −25°, −35°, −45° (in that order of preference, north first);
//     each is scored by the fraction of a 24 × 14 grid of rays through the frame that hit the terrain inside
//     the map (terrainCoverage); the first candidate with at least 90 % and every ray of the frame's lower
//     half on the terrain wins (a miss there is the map's edge in the foreground), else the best by
//     lower-half coverage, then whole-frame coverage. Candidates whose camera stands above the map come first
//     (from outside, the map's edge shows below the terrain); those outside count only when none is inside.
//     The camera is raised, if need be, to clear the terrain below it by 2 % of d.
//  4. Fog: density = 0.8 / the map's longer extent (per metre), the optical depth the built-in 10 km map was
//     tuned with (0.8 / 10240 m = 7.8·10⁻⁵ /m against its former fixed 8·10⁻⁵): the fog always reaches the
//     same fraction of the map, and thins with height as before (the renderer's falloff over the relief).
//  5. Aerial perspective (the physical sky): distances are scaled by min(1, 30 km / the longer extent) before
//     the atmosphere sees them, so any map's far side has the haze a 30 km map's has (real air hides a 300 km
//     map's far half; the picture would show haze, not the DEM). Not physical beyond 30 km, by choice.
// Deterministic: a pure function of the heights and spacing.
#pragma once

#include <glm/vec3.hpp>

#include "krajina/core/camera.h"
#include "krajina/core/heightfield.h"

namespace krajina {

struct FirstView {
  Camera camera;
  glm::dvec3 target_m{0.0};  // the point looked at: the centre of the area of most relief
  double relief_m = 0.0;     // that area's height span
  double coverage = 0.0;     // terrainCoverage of the chosen camera (0..1)
  double distance_m = 0.0;   // the slant distance of rule 2
};

// The rule above; aspect = width / height of the frame it is chosen for.
FirstView firstView(const Heightfield& field, double aspect = 16.0 / 9.0);

// The first view turned to a heading and pitch the user chose (--yaw, --pitch without --camera): the camera
// orbits the same target at the same distance, raised as rule 3 raises it, so it still looks at the area of
// most relief (the first view's own camera, moved to look west, could stand at the map's west edge and see
// nothing but the ground beyond it).
Camera firstViewFacing(const Heightfield& field, const FirstView& view, double yaw_deg, double pitch_deg);

// Fraction (0..1) of a cols × rows grid of rays through the frame (pixel centres) that hit the terrain inside
// the map, marched on the CPU with steps of half the height above the terrain (at least half a sample; an
// estimate: a slope steeper than 2:1 may be stepped through). An empty field covers nothing.
double terrainCoverage(const Heightfield& field, const Camera& camera, double aspect, int cols = 24,
                       int rows = 14);

// The aerial-perspective rule (5.): min(1, 30 km / max(extentX, extentZ)); 1 for an empty field.
double aerialDistanceScaleForExtent(const Heightfield& field);

// The fog rule (4.): 0.8 / max(extentX, extentZ) per metre; 0 for an empty or zero-extent field.
double fogDensityForExtent(const Heightfield& field);

}  // namespace krajina
