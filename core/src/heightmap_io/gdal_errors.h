// Private to core/src: GDAL's error messages of one call, collected per thread (CPLPushErrorHandlerEx) into
// the Error krajina returns, never printed on stderr. Shared by the GDAL loader and the GeoTIFF writer.
#pragma once

#ifdef KRAJINA_HAVE_GDAL

#include <cpl_error.h>

#include <string>

namespace krajina::heightmap_io {

// Collects CE_Failure/CE_Fatal messages of this thread while it lives; warnings are dropped.
class ScopedGdalErrors {
 public:
  ScopedGdalErrors() {
    CPLPushErrorHandlerEx(&ScopedGdalErrors::handle, this);
    CPLErrorReset();
  }
  ~ScopedGdalErrors() { CPLPopErrorHandler(); }
  ScopedGdalErrors(const ScopedGdalErrors&) = delete;
  ScopedGdalErrors& operator=(const ScopedGdalErrors&) = delete;

  // `fallback` for when GDAL said nothing (GDALOpenEx is silent when no driver recognises a file).
  std::string message(const char* fallback = "no message from GDAL") const {
    return messages_.empty() ? std::string(fallback) : messages_;
  }

 private:
  static void CPL_STDCALL handle(CPLErr level, CPLErrorNum /*number*/, const char* text) {
    auto* self = static_cast<ScopedGdalErrors*>(CPLGetErrorHandlerUserData());
    if (self == nullptr || level < CE_Failure || text == nullptr) return;
    if (!self->messages_.empty()) self->messages_ += "; ";
    self->messages_ += text;
  }

  std::string messages_;
};

}  // namespace krajina::heightmap_io

#endif
