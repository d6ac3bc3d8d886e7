// Private to CDLOD: the level-L grid's surface along one sample row (the per-level and per-node errors).
#pragma once

namespace krajina {

// The surface of the grid with a vertex every `step` samples (and on the last one) along sample row j, which
// lies at fraction v between the grid rows r0 and r1 (w samples each): each cell's two triangles (the shared
// grid's diagonal, NE to SW) are linear along the row, NW for u <= 1 − v and SE beyond. Writes w values.
void cdlodRowSurface(const float* r0, const float* r1, int w, int step, float v, float* out);

}  // namespace krajina
