// Pipeline state: each pass sets the whole state it needs from one struct (STYLE.md: no free-floating
// glEnable).
#pragma once

#include <epoxy/gl.h>

namespace krajina::gl {

// How a pass's colour meets what the target holds. Add: the source's colour (premultiplied by its coverage)
// added, for light that adds to what is behind it, as the sun's does. Over: the source over the target by its
// alpha (the debug overlay's tint).
enum class Blend { Off, Add, Over };

struct PipelineState {
  bool depthTest = true;
  GLenum depthFunc = GL_GREATER;  // reversed-Z
  bool depthWrite = true;
  bool cullBackFaces = true;  // counter-clockwise front faces
  Blend blend = Blend::Off;
  bool wireframe = false;

  // A pass over the whole target (sky cube faces, panoramas): no depth test or write, both faces drawn.
  static PipelineState fullScreen() {
    PipelineState s;
    s.depthTest = false;
    s.depthWrite = false;
    s.cullBackFaces = false;
    return s;
  }
};

// Sets every field of `state` (not a delta), plus the clip convention krajina uses everywhere.
void applyPipeline(const PipelineState& state);

}  // namespace krajina::gl
