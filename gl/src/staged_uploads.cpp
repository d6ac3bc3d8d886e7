// Texture uploads spread over frames (staged_uploads.h).
#include "staged_uploads.h"

#include <algorithm>

namespace krajina::gl {

void StagedUploads::add(const UploadJob& job) {
  jobs_.push_back({job, 0, !job.generateMipmaps});
}

std::size_t StagedUploads::generationCost(const UploadJob& j) {
  std::size_t bytes = 0;
  for (int w = j.width, h = j.height; w > 1 || h > 1; w = std::max(1, w / 2), h = std::max(1, h / 2))
    bytes += std::size_t(w) * std::size_t(h) * std::size_t(j.bytesPerTexel);
  return bytes;
}

std::size_t StagedUploads::remainingBytes() const {
  std::size_t bytes = 0;
  for (const Job& j : jobs_) {
    bytes += std::size_t(j.upload.height - j.next_row) * rowBytes(j.upload);
    if (!j.generated) bytes += generationCost(j.upload);
  }
  return bytes;
}

std::size_t StagedUploads::step(std::size_t budget) {
  std::size_t spent = 0;
  while (!jobs_.empty()) {
    Job& j = jobs_.front();
    const UploadJob& u = j.upload;
    if (j.next_row < u.height) {
      const std::size_t row = rowBytes(u);
      const std::size_t left = budget > spent ? budget - spent : 0;
      int rows = int(std::min<std::size_t>(std::size_t(u.height - j.next_row), left / row));
      if (rows == 0) {
        if (spent > 0) return spent;  // the budget is spent; a step with nothing done yet takes one row
        rows = 1;
      }
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTextureSubImage2D(u.texture, u.level, 0, j.next_row, u.width, rows, u.format, u.type,
                          static_cast<const std::uint8_t*>(u.texels) + std::size_t(j.next_row) * row);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      j.next_row += rows;
      spent += std::size_t(rows) * row;
      continue;
    }
    if (!j.generated) {
      const std::size_t cost = generationCost(u);
      if (spent > 0 && spent + cost > budget) return spent;
      glGenerateTextureMipmap(u.texture);
      j.generated = true;
      spent += cost;
      continue;
    }
    jobs_.erase(jobs_.begin());
  }
  return spent;
}

}  // namespace krajina::gl
