#include "nsprc/prc/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace nsprc {

int ParallelThreads(int count, int threads) {
  if (count <= 0) return 0;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::clamp(threads > 0 ? threads : hardware, 1, count);
}

int ParallelFor(int count, int threads, const std::function<void(int worker, int index)>& body,
                const std::function<void(int done, int total)>& progress) {
  const int workers = ParallelThreads(count, threads);
  if (workers == 0) return 0;
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards `done`, `failure` and the progress callback
  int done = 0;
  std::exception_ptr failure;
  auto fail = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    if (!failure) failure = std::current_exception();
    stop = true;
  };
  auto work = [&](int worker) {
    for (int index = next++; index < count && !stop; index = next++) {
      try {
        body(worker, index);
      } catch (...) {
        fail();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (!progress || stop) continue;
      try {
        progress(done, count);
      } catch (...) {
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (int worker = 1; worker < workers; ++worker) pool.emplace_back(work, worker);
  } catch (...) {  // no thread to be had: stop the ones started, then report it
    fail();
  }
  work(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return workers;
}

}  // namespace nsprc
