#pragma once

#include <chrono>
#include <string>

namespace nsprc::cli {

// A one-line progress report on stderr, redrawn in place
//   brute force: [=========>          ] 120/250 phases, 14.2 s, ~15 s left
// and cleared by Clear() or the destructor, when stderr is a terminal. Into a log or a pipe it
// writes the same as a plain line every 30 s of a long run instead (a batch job's log shows how
// far it got), and nothing for a run shorter than that, so that tests stay clean. Not
// thread-safe: callers serialise (ProgressCallback does).
class ProgressBar {
 public:
  ProgressBar(std::string label, std::string unit);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Update(int done, int total);
  void Clear();

 private:
  using Clock = std::chrono::steady_clock;

  bool terminal_;
  bool drawn_ = false;
  std::string label_;
  std::string unit_;
  Clock::time_point start_;
  Clock::time_point last_draw_;
};

}  // namespace nsprc::cli
