#include "nsprc/io/staged_folder.h"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "nsprc/io/atomic_file.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

std::filesystem::path Sibling(const std::filesystem::path& target, const std::string& suffix) {
  return target.parent_path() / (target.filename().string() + suffix);
}

// Why `dir` may not be replaced ("" if it may): it must be empty or an earlier run's output, its
// summary.json (bench.json for nsprc bench) saying nsprc wrote it, and hold nothing beyond what
// that run wrote ("written" in its summary, where it has one). The target is replaced whole, so a
// folder of the user's own files, or a run's with files of the user's added, must never be one.
std::string WhyNotReplaceable(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::is_empty(dir, ec) || ec) return "";
  for (const char* name : {"summary.json", "bench.json"}) {
    std::ifstream in(dir / name);
    std::ostringstream text;
    text << in.rdbuf();
    // nsprc's provenance comes first: "tool": "nsprc" near the top.
    if (text.str().substr(0, 400).find("\"tool\": \"nsprc\"") == std::string::npos) continue;
    // A run's summary without "written" (an earlier version's, a truncated one) is replaced.
    const nlohmann::json summary = nlohmann::json::parse(text.str(), nullptr, false);
    if (!summary.is_object()) return "";
    const auto written = summary.find("written");
    if (written == summary.end() || !written->is_array()) return "";
    std::set<std::string> ours;
    for (const auto& w : *written) {
      if (w.is_string()) ours.insert(w.get<std::string>());
    }
    std::set<std::string> others;  // in order: the message is the same every time
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string file = entry.path().filename().string();
      if (!file.starts_with(".") && ours.count(file) == 0) others.insert(file);
    }
    if (others.empty()) return "";
    std::string list;
    for (const std::string& file : others) list += (list.empty() ? "" : ", ") + file;
    return "holds files that its nsprc run did not write (" + list + ")";
  }
  return "holds files that are not an nsprc run's (no summary.json of one)";
}

}  // namespace

StagedFolder::StagedFolder(std::filesystem::path target) {
  std::error_code ec;
  // Absolute, so that "." or "out/" still has a parent to stage beside.
  target_ = std::filesystem::weakly_canonical(std::filesystem::absolute(target), ec);
  if (ec || target_.filename().empty()) target_ = std::filesystem::absolute(target);
  if (target_.filename().empty()) target_ = target_.parent_path();
  if (std::filesystem::exists(target_, ec) && !std::filesystem::is_directory(target_, ec)) {
    throw InputError("output path " + QuotePath(target.string()) + " exists and is not a folder");
  }
  if (std::filesystem::is_directory(target_, ec)) {
    const std::string why = WhyNotReplaceable(target_);
    if (!why.empty()) {
      throw InputError("output folder " + QuotePath(target.string()) + " " + why +
                       ": a run replaces its output folder whole, so choose a new or empty "
                       "folder");
    }
  }
  EnsureDirectory(target_.parent_path());

  std::string lock_name = ".";  // hidden; built in steps (GCC 12 -Wrestrict false positive)
  lock_name += target_.filename().string();
  lock_name += ".nsprc-lock";
  const std::filesystem::path lock = target_.parent_path() / lock_name;
  lock_fd_ = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw InputError("cannot lock output folder " + QuotePath(target.string()) + ": " +
                     std::strerror(errno));
  }
  if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    close(lock_fd_);
    lock_fd_ = -1;
    throw InputError("output folder " + QuotePath(target.string()) +
                     " is in use by another nsprc run; wait for it or choose another --out");
  }
  // With the lock held no other run writes this target: a staging folder beside it is a killed
  // run's (one that a second signal or SIGKILL ended before it could clean up).
  const std::string name = target_.filename().string();
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(target_.parent_path(), ec)) {
    const std::string sibling = entry.path().filename().string();
    if (sibling.starts_with(name + ".nsprc-running-")) {
      stale.push_back(entry.path());
    }
  }
  for (const auto& path : stale) {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  staging_ = Sibling(target_, ".nsprc-running-" + std::to_string(getpid()));
  std::filesystem::remove_all(staging_, ec);
  EnsureDirectory(staging_);
}

StagedFolder::~StagedFolder() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove_all(staging_, ignored);
  }
  if (lock_fd_ >= 0) close(lock_fd_);  // releases the lock; the empty lock file may stay
}

void StagedFolder::Commit() {
  std::error_code ec;
  if (!std::filesystem::exists(target_, ec)) {
    if (rename(staging_.c_str(), target_.c_str()) != 0) {
      throw OutputError("cannot move " + QuotePath(staging_.string()) + " to " +
                        QuotePath(target_.string()) + ": " + std::strerror(errno));
    }
    committed_ = true;
    return;
  }
  // One atomic exchange: the target is never missing nor mixed. The old run's files end up in
  // the staging path and go.
  if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    // A file system without the exchange: two renames, the target briefly absent, never mixed.
    const std::filesystem::path old = Sibling(target_, ".nsprc-old-" + std::to_string(getpid()));
    std::filesystem::remove_all(old, ec);
    if (rename(target_.c_str(), old.c_str()) != 0 ||
        rename(staging_.c_str(), target_.c_str()) != 0) {
      throw OutputError("cannot replace " + QuotePath(target_.string()) + " by " +
                        QuotePath(staging_.string()) + ": " + std::strerror(errno));
    }
    std::filesystem::remove_all(old, ec);
    committed_ = true;
    return;
  }
  std::filesystem::remove_all(staging_, ec);
  committed_ = true;
}

}  // namespace nsprc
