#include "nsprc/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

// What the operating system said, e.g. "No space left on device".
std::string Reason(int error) { return std::strerror(error); }

}  // namespace

void EnsureDirectory(const std::filesystem::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw InputError("output path " + QuotePath(dir.string()) + " exists and is not a directory");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw InputError("cannot create directory " + QuotePath(dir.string()) + ": " + ec.message());
  }
  // Refused here, before any work, rather than when the first result is written.
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError("cannot write into " + QuotePath(dir.string()) + ": " + Reason(errno));
  }
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  EnsureDirectory(path.parent_path());
  // The process id keeps two runs writing the same file from sharing a temporary.
  std::filesystem::path temporary = path;
  temporary += ".partial-" + std::to_string(getpid());
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw OutputError("cannot write " + QuotePath(temporary.string()) + ": " + Reason(errno));
  }
  const auto fail = [&](const std::string& what) {
    const int error = errno;
    close(fd);
    unlink(temporary.c_str());
    throw OutputError(what + " " + QuotePath(path.string()) + " failed: " + Reason(error));
  };
  for (size_t written = 0; written < content.size();) {
    const ssize_t n = write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("writing");
    written += static_cast<size_t>(n);
  }
  if (close(fd) != 0) {
    const int error = errno;
    unlink(temporary.c_str());
    throw OutputError("writing " + QuotePath(path.string()) + " failed: " + Reason(error));
  }
  if (rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    unlink(temporary.c_str());
    throw OutputError("cannot move output into " + QuotePath(path.string()) + ": " + Reason(error));
  }
}

}  // namespace nsprc
