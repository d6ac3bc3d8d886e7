#include "krajina/gl/shaders.h"

#include <set>
#include <span>
#include <sstream>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace krajina::gl {
namespace embedded {
extern const std::pair<std::string_view, std::string_view> kShaders[];
extern const std::size_t kShaderCount;
}  // namespace embedded

namespace {

const std::string_view* findEmbedded(std::string_view name) {
  for (std::size_t k = 0; k < embedded::kShaderCount; ++k)
    if (embedded::kShaders[k].first == name) return &embedded::kShaders[k].second;
  return nullptr;
}

Status appendResolved(std::string_view name, std::set<std::string, std::less<>>& seen, std::string& out) {
  if (seen.count(name)) return Ok{};  // include once
  seen.emplace(name);
  const std::string_view* text = findEmbedded(name);
  if (!text) return Error{fmt::format("shader '{}' is not embedded in this build", name)};
  std::istringstream in{std::string(*text)};
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto pos = line.find("#include");
    if (pos != std::string::npos && line.find_first_not_of(" \t") == pos) {
      // <...>: a C++ header, in a section the GLSL preprocessor skips (#ifdef __cplusplus, uniform_blocks.h).
      if (line.find('<', pos) != std::string::npos) continue;
      const auto q0 = line.find('"'), q1 = line.rfind('"');
      if (q0 == std::string::npos || q1 <= q0)
        return Error{fmt::format("{}:{}: malformed #include", name, line_no)};
      if (auto st = appendResolved(std::string_view(line).substr(q0 + 1, q1 - q0 - 1), seen, out); !st)
        return Error{fmt::format("{}:{}: {}", name, line_no, st.error().message)};
      continue;
    }
    out += line;
    out += '\n';
  }
  return Ok{};
}

Result<GLenum> stageOf(std::string_view file) {
  if (file.ends_with(".vert")) return GLenum(GL_VERTEX_SHADER);
  if (file.ends_with(".frag")) return GLenum(GL_FRAGMENT_SHADER);
  if (file.ends_with(".comp")) return GLenum(GL_COMPUTE_SHADER);
  return Error{fmt::format("shader '{}': unknown stage (expected .vert, .frag or .comp)", file)};
}

Result<std::string> withDefines(std::string source, std::string_view file,
                                std::span<const std::string_view> defines) {
  if (defines.empty()) return source;
  // After the #version line, which must come first.
  const auto eol = source.find('\n');
  if (!source.starts_with("#version") || eol == std::string::npos)
    return Error{fmt::format("shader {}: defines need a #version line first", file)};
  std::string lines;
  for (std::string_view d : defines) lines += fmt::format("#define {}\n", d);
  source.insert(eol + 1, lines);
  return source;
}

}  // namespace

Result<std::string> shaderSource(std::string_view name) {
  std::set<std::string, std::less<>> seen;
  std::string out;
  if (auto st = appendResolved(name, seen, out); !st) return st.error();
  return out;
}

Result<Program> buildProgram(std::initializer_list<std::string_view> files) {
  return buildProgram(files, {});
}

Result<Program> buildProgram(std::initializer_list<std::string_view> files,
                             std::span<const std::string_view> defines) {
  Program program(glCreateProgram());
  std::vector<Shader> shaders;
  for (std::string_view file : files) {
    auto stage = stageOf(file);
    if (!stage) return stage.error();
    auto source = shaderSource(file);
    if (!source) return source.error();
    source = withDefines(std::move(*source), file, defines);
    if (!source) return source.error();
    Shader shader(glCreateShader(*stage));
    const char* text = source->c_str();
    glShaderSource(shader.id(), 1, &text, nullptr);
    glCompileShader(shader.id());
    GLint ok = 0;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (!ok) {
      GLint len = 0;
      glGetShaderiv(shader.id(), GL_INFO_LOG_LENGTH, &len);
      std::string log(std::size_t(std::max(len, 1)), '\0');
      glGetShaderInfoLog(shader.id(), len, nullptr, log.data());
      return Error{fmt::format("shader {}: compile failed: {}", file, log.c_str())};
    }
    glAttachShader(program.id(), shader.id());
    shaders.push_back(std::move(shader));
  }
  glLinkProgram(program.id());
  GLint ok = 0;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(program.id(), len, nullptr, log.data());
    return Error{fmt::format("program link failed: {}", log.c_str())};
  }
  for (auto& s : shaders) glDetachShader(program.id(), s.id());
  return program;
}

}  // namespace krajina::gl
