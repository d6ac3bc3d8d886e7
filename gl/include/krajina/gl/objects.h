// Move-only RAII wrappers for OpenGL 4.5 objects (direct state access only). Each has id(), release() (gives
// the name up without deleting it) and an explicit empty state (id() == 0).
#pragma once

#include <epoxy/gl.h>

#include <utility>

namespace krajina::gl {

// Deleter signature: void(GLuint). Create functions are called by the named constructors below.
template <void (*Delete)(GLuint)>
class Object {
 public:
  Object() = default;
  explicit Object(GLuint id) : id_(id) {}
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Object& operator=(Object&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  ~Object() { reset(); }

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  GLuint release() { return std::exchange(id_, 0); }
  void reset() {
    if (id_ != 0) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

namespace detail {
inline void deleteBuffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
inline void deleteTexture(GLuint id) {
  glDeleteTextures(1, &id);
}
inline void deleteVertexArray(GLuint id) {
  glDeleteVertexArrays(1, &id);
}
inline void deleteFramebuffer(GLuint id) {
  glDeleteFramebuffers(1, &id);
}
inline void deleteQuery(GLuint id) {
  glDeleteQueries(1, &id);
}
inline void deleteProgram(GLuint id) {
  glDeleteProgram(id);
}
inline void deleteShader(GLuint id) {
  glDeleteShader(id);
}
}  // namespace detail

using Buffer = Object<detail::deleteBuffer>;
using Texture = Object<detail::deleteTexture>;
using VertexArray = Object<detail::deleteVertexArray>;
using Framebuffer = Object<detail::deleteFramebuffer>;
using Query = Object<detail::deleteQuery>;
using Program = Object<detail::deleteProgram>;
using Shader = Object<detail::deleteShader>;

inline Buffer createBuffer(GLsizeiptr bytes, const void* data, GLbitfield flags) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  glNamedBufferStorage(id, bytes, data, flags);
  return Buffer(id);
}
inline Texture createTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}
inline VertexArray createVertexArray() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return VertexArray(id);
}
inline Framebuffer createFramebuffer() {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  return Framebuffer(id);
}
// Linear filtering (min_filter for a mipmapped texture) and clamp to edge in every direction: how the maps
// and LUTs of the renderer are sampled.
inline void setLinearClamp(GLuint texture, GLenum min_filter = GL_LINEAR) {
  glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GLint(min_filter));
  glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(texture, wrap, GL_CLAMP_TO_EDGE);
}
// Immutable storage of width × height (each face for a cube map), linear and clamped.
inline Texture createTexture2D(GLenum target, GLenum format, int width, int height, int levels = 1) {
  Texture t = createTexture(target);
  glTextureStorage2D(t.id(), levels, format, width, height);
  setLinearClamp(t.id(), levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  return t;
}
inline Query createQuery(GLenum target) {
  GLuint id = 0;
  glCreateQueries(target, 1, &id);
  return Query(id);
}

}  // namespace krajina::gl
