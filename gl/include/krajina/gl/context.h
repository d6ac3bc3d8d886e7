// GL contexts and the KHR_debug error counter.
//
// HeadlessContext: EGL surfaceless (Mesa's EGL_PLATFORM_SURFACELESS_MESA, falling back to the default
// display), OpenGL 4.5 core, a debug context. The viewer's windowed context lives in apps (only it touches
// SDL2).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "krajina/core/result.h"

namespace krajina::gl {

// Installs a KHR_debug callback on the current context that counts GL_DEBUG_TYPE_ERROR messages (and logs
// them, and high-severity others, to stderr). Tests assert the count stayed at zero.
class DebugMessenger {
 public:
  void install();
  std::uint64_t errorCount() const { return errors_; }
  std::uint64_t warningCount() const { return warnings_; }
  void reset() { errors_ = warnings_ = 0; }

 private:
  static void callback(unsigned source, unsigned type, unsigned id, unsigned severity, int length,
                       const char* message, const void* user);
  std::uint64_t errors_ = 0;
  std::uint64_t warnings_ = 0;
};

struct ContextInfo {
  std::string renderer, version, vendor;
  bool software = false;  // llvmpipe / softpipe / swrast
};
// Of the current context.
ContextInfo queryContextInfo();

class HeadlessContext {
 public:
  static Result<std::unique_ptr<HeadlessContext>> create();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  DebugMessenger& debug() { return debug_; }
  const ContextInfo& info() const { return info_; }

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  DebugMessenger debug_;
  ContextInfo info_;
};

}  // namespace krajina::gl
