#pragma once

#include <filesystem>
#include <string_view>

namespace nsprc {

// Writes `content` to `path` whole or not at all: into a temporary file beside it, then renamed.
// Creates missing parent directories. Throws InputError if a parent is not a directory or cannot
// be written into, and OutputError if writing fails, each naming the path and the system's reason.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// Creates `dir` (and parents) if needed; throws InputError if it exists and is not a directory,
// or cannot be created or written into.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace nsprc
