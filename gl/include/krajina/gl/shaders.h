// Shaders are real .vert/.frag/.comp files under gl/shaders/, embedded into the binary at build time (so the
// program runs from any directory). `#include "name.glsl"` lines are resolved against the embedded files,
// once each. bindings.h is shared by C++ and GLSL.
#pragma once

#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include "krajina/core/result.h"
#include "krajina/gl/objects.h"

namespace krajina::gl {

// The text of an embedded shader file after include resolution; Error if it or an include is missing.
Result<std::string> shaderSource(std::string_view name);

// Compiles and links the named stages (stage from the extension: .vert, .frag, .comp). Errors carry the
// compiler's log, with the file name.
Result<Program> buildProgram(std::initializer_list<std::string_view> files);
// The same with `#define NAME` (or `NAME VALUE`) lines after each stage's #version line: a program variant.
Result<Program> buildProgram(std::initializer_list<std::string_view> files,
                             std::span<const std::string_view> defines);

}  // namespace krajina::gl
