#pragma once

#include <exception>
#include <functional>

namespace nsprc {

// Thrown by a progress callback to stop a run early (Ctrl-C, a time limit): ParallelFor rethrows
// it like any other exception, and the analyses that run in parallel catch it, keep the items
// already done and mark their result interrupted.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

// Runs body(worker, index) for every index in [0, count) on `threads` workers (0: every hardware
// thread; never more than count). The calling thread is worker 0; the others are 1 .. n - 1, so a
// caller can keep per-worker state (e.g. a model clone) in a vector of n slots, n given by
// ParallelThreads(count, threads). Indices are handed out in increasing order, one at a time.
//
// `progress(done, total)` is called after each index, serialised (done rises by one each call,
// up to count). The first exception thrown by `body` or `progress` stops the handing out of
// indices; it is rethrown once every worker has finished its current index (a caller cancels
// by throwing from `progress`). Returns the number of workers used.
int ParallelFor(int count, int threads, const std::function<void(int worker, int index)>& body,
                const std::function<void(int done, int total)>& progress = {});

// The number of workers ParallelFor(count, threads, ...) uses: threads (or the hardware's count
// for 0), at most count, at least 1 (0 for count <= 0).
int ParallelThreads(int count, int threads);

}  // namespace nsprc
