#include "krajina/gl/context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <string_view>

#include <fmt/format.h>

namespace krajina::gl {

void DebugMessenger::callback(unsigned /*source*/, unsigned type, unsigned /*id*/, unsigned severity,
                              int length, const char* message, const void* user) {
  auto* self = static_cast<DebugMessenger*>(const_cast<void*>(user));
  const std::string_view text(message,
                              length < 0 ? std::char_traits<char>::length(message) : std::size_t(length));
  if (type == GL_DEBUG_TYPE_ERROR) {
    ++self->errors_;
    fmt::print(stderr, "GL error: {}\n", text);
  } else if (severity == GL_DEBUG_SEVERITY_HIGH || severity == GL_DEBUG_SEVERITY_MEDIUM) {
    ++self->warnings_;
    fmt::print(stderr, "GL warning: {}\n", text);
  }
}

void DebugMessenger::install() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(reinterpret_cast<GLDEBUGPROC>(&DebugMessenger::callback), this);
  glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
}

ContextInfo queryContextInfo() {
  ContextInfo info;
  auto str = [](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s ? s : "");
  };
  info.renderer = str(GL_RENDERER);
  info.version = str(GL_VERSION);
  info.vendor = str(GL_VENDOR);
  for (const char* soft : {"llvmpipe", "softpipe", "swrast", "SwiftShader"})
    if (info.renderer.find(soft) != std::string::npos) info.software = true;
  return info;
}

Result<std::unique_ptr<HeadlessContext>> HeadlessContext::create() {
  EGLDisplay display = EGL_NO_DISPLAY;
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
    display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY) return Error{"EGL: no display (is Mesa's EGL installed?)"};
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor))
    return Error{fmt::format("EGL: eglInitialize failed (0x{:x})", eglGetError())};
  if (!eglBindAPI(EGL_OPENGL_API)) return Error{"EGL: the desktop OpenGL API is not available"};

  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint config_count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &config_count) || config_count == 0)
    config = nullptr;
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    4,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_CONTEXT_OPENGL_DEBUG,
                                    EGL_TRUE,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) {
    eglTerminate(display);
    return Error{fmt::format("EGL: cannot create an OpenGL 4.5 core context (0x{:x})", eglGetError())};
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    eglTerminate(display);
    return Error{fmt::format("EGL: eglMakeCurrent without a surface failed (0x{:x})", eglGetError())};
  }
  std::unique_ptr<HeadlessContext> ctx(new HeadlessContext());
  ctx->display_ = display;
  ctx->context_ = context;
  ctx->info_ = queryContextInfo();
  ctx->debug_.install();
  return ctx;
}

HeadlessContext::~HeadlessContext() {
  auto display = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  eglTerminate(display);
}

}  // namespace krajina::gl
