// writePng through libspng (raster_write.h). Based on: libspng 0.7 docs (encode to a buffer, IHDR, the
// compression-level and filter options). Filters: libspng's default adaptive choice per row.
#include <spng.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "krajina/core/file_io.h"
#include "krajina/core/raster_write.h"

namespace krajina {

Status writePng(const std::string& path, const RasterView& image, int zlib_level) {
  const int bits = image.type == SampleType::UInt8 ? 8 : image.type == SampleType::UInt16 ? 16 : 0;
  if (bits == 0) return Error{path + ": PNG holds 8- or 16-bit samples, not floats"};
  if (image.channels != 1 && image.channels != 3)
    return Error{fmt::format("{}: PNG writer takes 1 or 3 channels, not {}", path, image.channels)};
  if (image.width < 1 || image.height < 1)
    return Error{fmt::format("{}: empty image {} x {}", path, image.width, image.height)};
  const std::size_t bytes = std::size_t(image.width) * std::size_t(image.height) *
                            std::size_t(image.channels) * std::size_t(bits / 8);
  if (image.data.size() != bytes)
    return Error{fmt::format("{}: {} bytes of samples for a {} x {} x {} image of {} bytes", path,
                             image.data.size(), image.width, image.height, image.channels, bytes)};

  std::unique_ptr<spng_ctx, decltype(&spng_ctx_free)> ctx(spng_ctx_new(SPNG_CTX_ENCODER), &spng_ctx_free);
  if (!ctx) return Error{path + ": PNG encoder: out of memory"};
  spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
  spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, std::clamp(zlib_level, 0, 9));
  spng_ihdr ihdr{};
  ihdr.width = std::uint32_t(image.width);
  ihdr.height = std::uint32_t(image.height);
  ihdr.bit_depth = std::uint8_t(bits);
  ihdr.color_type = image.channels == 3 ? SPNG_COLOR_TYPE_TRUECOLOR : SPNG_COLOR_TYPE_GRAYSCALE;
  if (int err = spng_set_ihdr(ctx.get(), &ihdr); err != 0)
    return Error{fmt::format("{}: PNG header: {}", path, spng_strerror(err))};
  if (int err = spng_encode_image(ctx.get(), image.data.data(), image.data.size(), SPNG_FMT_PNG,
                                  SPNG_ENCODE_FINALIZE);
      err != 0)
    return Error{fmt::format("{}: PNG encoding: {}", path, spng_strerror(err))};
  std::size_t size = 0;
  int err = 0;
  std::unique_ptr<void, decltype(&std::free)> png(spng_get_png_buffer(ctx.get(), &size, &err), &std::free);
  if (!png || err != 0) return Error{fmt::format("{}: PNG encoding: {}", path, spng_strerror(err))};
  const auto* begin = static_cast<const std::uint8_t*>(png.get());
  return writeWholeFile(path, std::span<const std::uint8_t>(begin, size));
}

}  // namespace krajina
