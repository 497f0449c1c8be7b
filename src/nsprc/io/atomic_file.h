#pragma once

#include <filesystem>
#include <string_view>

namespace nsprc {

// Writes `content` to `path` whole or not at all: into a temporary file beside it, then renamed.
// Creates missing parent directories. Throws InputError if a parent is not a directory and
// std::runtime_error if writing fails, each naming the path.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// Creates `dir` (and parents) if needed; throws InputError if it exists and is not a directory.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace nsprc
