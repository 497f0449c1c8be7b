#pragma once

#include <filesystem>

namespace nsprc {

// An output folder written all or nothing. A run writes into a fresh folder beside the target
// (TARGET.nsprc-running-PID) and Commit() swaps it in whole, so that a reader of TARGET sees the
// previous run's files or this run's, never a mix. While it lives it holds a lock beside the
// target: a second run into the same target is refused. Without Commit() (the run threw) the
// staging folder is removed and the target is left as it was.
class StagedFolder {
 public:
  // Throws InputError naming the target if it exists and is not a folder, cannot be created or
  // written into, or is in use by another run.
  explicit StagedFolder(std::filesystem::path target);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& staging() const { return staging_; }
  // Swaps the staging folder in as the target; throws OutputError naming the paths and the
  // system's reason if it cannot.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

}  // namespace nsprc
