// A pass: one step of the frame that states everything it needs — the target it draws into, its pipeline
// state, its program, the textures and buffers it reads and its draw calls. runPass binds exactly those and
// unbinds them afterwards, so no pass can depend on what another one bound (a forgotten input reads texture
// 0, black, and the tests see it). The renderer's frame is a short list of passes (gl/src/renderer.cpp).
#pragma once

#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

#include "krajina/gl/objects.h"
#include "krajina/gl/pipeline.h"

namespace krajina::gl {

struct PassTarget {
  GLuint framebuffer = 0;  // 0: the default framebuffer (a window)
  int width = 0, height = 0;
};

struct TextureInput {
  GLuint unit;  // the sampler's binding (shaders/bindings.h)
  GLuint texture;
};

struct BufferInput {
  GLenum target;  // GL_UNIFORM_BUFFER or GL_SHADER_STORAGE_BUFFER
  GLuint index;   // the block's binding (shaders/bindings.h)
  GLuint buffer;
};

struct Pass {
  std::string_view name;
  PassTarget target;
  PipelineState state;
  GLuint program = 0;
  std::vector<TextureInput> textures;
  std::vector<BufferInput> buffers;
  // Cleared before the draw when set (reversed-Z clears depth to 0: infinitely far).
  std::optional<glm::vec4> clearColor;
  std::optional<float> clearDepth;
  // Issues the draw calls (with the program bound); binds and unbinds its own vertex array.
  std::function<void()> draw;

  Pass& read(GLuint unit, GLuint texture) {
    textures.push_back({unit, texture});
    return *this;
  }
  Pass& uniforms(GLuint index, GLuint buffer) {
    buffers.push_back({GL_UNIFORM_BUFFER, index, buffer});
    return *this;
  }
  Pass& storage(GLuint index, GLuint buffer) {
    buffers.push_back({GL_SHADER_STORAGE_BUFFER, index, buffer});
    return *this;
  }
};

// Binds the pass's target (with a viewport of its size), state, program and inputs, clears, draws, then
// unbinds the program, inputs and target. Precondition: pass.draw is set.
void runPass(const Pass& pass);
// The same for a pass outside the frame's list (a cube map face, a panorama): restores the draw framebuffer
// and viewport bound before it.
void runOffscreenPass(const Pass& pass);

}  // namespace krajina::gl
