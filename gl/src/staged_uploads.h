// Private: texture uploads spread over frames (a streamed terrain's next window, Renderer::stageTerrain).
// Each job is one level of a texture from tightly packed rows the caller keeps alive until done(); step()
// uploads whole rows with glTextureSubImage2D until its byte budget is spent. A job may instead end with
// glGenerateTextureMipmap (all levels in one call, charged the bytes it reads, about 4/3 of level 0, in a
// step of its own: a budget cannot split it, so a stage that must stay within its budget gives the levels
// as rows: colourMapLevels). A step always makes progress (at least one row), so a budget smaller than a
// row still finishes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "krajina/gl/objects.h"

namespace krajina::gl {

struct UploadJob {
  GLuint texture = 0;
  int width = 0, height = 0;
  GLenum format = GL_RED, type = GL_FLOAT;  // of the client rows
  int bytesPerTexel = 4;
  const void* texels = nullptr;  // width × height, row-major, no padding
  int level = 0;
  bool generateMipmaps = false;  // after the rows, glGenerateTextureMipmap (level 0 jobs)
};

class StagedUploads {
 public:
  void add(const UploadJob& job);
  void clear() { jobs_.clear(); }
  bool done() const { return jobs_.empty(); }
  // Uploads at most budget_bytes (at least one row; a mipmap generation may exceed it); returns the bytes
  // charged.
  std::size_t step(std::size_t budget_bytes);
  // What the jobs left still cost (rows and levels), in step()'s bytes.
  std::size_t remainingBytes() const;

 private:
  struct Job {
    UploadJob upload;
    int next_row = 0;  // rows uploaded so far
    bool generated = false;
  };
  static std::size_t rowBytes(const UploadJob& j) {
    return std::size_t(j.width) * std::size_t(j.bytesPerTexel);
  }
  // What glGenerateTextureMipmap reads: every level but the last.
  static std::size_t generationCost(const UploadJob& j);
  std::vector<Job> jobs_;
};

}  // namespace krajina::gl
