// Safe whole-file reads and writes for everything krajina writes (images, meshes, CSV, JSON) and small text
// inputs (settings). Targets that are not regular files — directories, FIFOs, devices (also through a
// symlink) — are refused instead of written into, replaced, or read forever.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "krajina/core/result.h"

namespace krajina {

// The file name's extension in lower case, with the dot (".png"), or "" when there is none.
std::string lowerExtension(const std::string& path);

// Ok when `path` is missing (it will be created) or a regular file; an Error naming it otherwise.
Status checkOutputPath(const std::string& path);

// checkOutputPath, then writes the bytes whole; a short write or a failing close (e.g. a full disk) is an
// Error and the partial file is removed.
Status writeWholeFile(const std::string& path, std::span<const std::uint8_t> bytes);
Status writeWholeFile(const std::string& path, std::string_view text);

// A regular file of at most max_bytes, read whole; `what` names the file's role in messages ("settings
// file").
Result<std::string> readSmallTextFile(const std::string& path, std::size_t max_bytes, std::string_view what);

}  // namespace krajina
