#include "nsprc/sim/chunked_doubles.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <stdexcept>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace nsprc {
namespace {

constexpr std::size_t kHugePage = std::size_t{1} << 21;  // 2 MiB
constexpr std::size_t kFirstChunk = (std::size_t{1} << 16) / sizeof(double);
constexpr std::size_t kLargestChunk = kHugePage / sizeof(double);
constexpr std::size_t kPooledChunks = 128;  // 256 MB

// Freed chunks of the largest size, for reuse.
class ChunkPool {
 public:
  double* Take() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        double* p = free_.back();
        free_.pop_back();
        return p;
      }
    }
    void* p = std::aligned_alloc(kHugePage, kHugePage);
    if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    madvise(p, kHugePage, MADV_HUGEPAGE);  // a hint: without huge pages, ordinary ones
#endif
    return static_cast<double*>(p);
  }
  void GiveBack(double* p) noexcept {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (free_.size() < kPooledChunks) {
        free_.push_back(p);  // reserved up to kPooledChunks when the pool was made
        return;
      }
    }
    std::free(p);
  }
  ChunkPool() { free_.reserve(kPooledChunks); }

 private:
  std::mutex mutex_;
  std::vector<double*> free_;
};

// Never destroyed: records that outlive static destruction (a Python object freed at exit) may
// still give their chunks back.
ChunkPool& Pool() {
  static ChunkPool* pool = new ChunkPool;
  return *pool;
}

double* NewChunk(std::size_t capacity) {
  if (capacity == kLargestChunk) return Pool().Take();
  auto* p = static_cast<double*>(std::malloc(capacity * sizeof(double)));
  if (!p) throw std::bad_alloc();
  return p;
}

void FreeChunk(double* p, std::size_t capacity) noexcept {
  if (capacity == kLargestChunk) {
    Pool().GiveBack(p);
  } else {
    std::free(p);
  }
}

}  // namespace

ChunkedDoubles ChunkedDoubles::ViewOf(const ChunkedDoubles& owner) {
  ChunkedDoubles view;
  view.chunks_ = owner.chunks_;
  view.owns_ = false;
  return view;
}

ChunkedDoubles::ChunkedDoubles(const ChunkedDoubles& other) {
  chunks_.reserve(other.chunks_.size());
  try {
    for (const Chunk& c : other.chunks_) {
      chunks_.push_back({NewChunk(c.capacity), c.size, c.capacity});  // reserved: no throw
      std::memcpy(chunks_.back().data, c.data, c.size * sizeof(double));
    }
  } catch (...) {
    Release();
    throw;
  }
}

ChunkedDoubles& ChunkedDoubles::operator=(const ChunkedDoubles& other) {
  if (this != &other) *this = ChunkedDoubles(other);
  return *this;
}

ChunkedDoubles::ChunkedDoubles(ChunkedDoubles&& other) noexcept
    : chunks_(std::exchange(other.chunks_, {})), owns_(std::exchange(other.owns_, true)) {}

ChunkedDoubles& ChunkedDoubles::operator=(ChunkedDoubles&& other) noexcept {
  if (this != &other) {
    Release();
    chunks_ = std::exchange(other.chunks_, {});
    owns_ = std::exchange(other.owns_, true);
  }
  return *this;
}

ChunkedDoubles::~ChunkedDoubles() { Release(); }

void ChunkedDoubles::Release() noexcept {
  if (owns_) {
    for (const Chunk& c : chunks_) FreeChunk(c.data, c.capacity);
  }
  chunks_.clear();
}

ChunkedDoubles::Position ChunkedDoubles::Append(const double* data, std::size_t count) {
  if (!owns_) throw std::logic_error("ChunkedDoubles::Append: a view is read-only");
  if (chunks_.empty() || chunks_.back().size + count > chunks_.back().capacity) {
    const std::size_t grown =
        chunks_.empty() ? kFirstChunk
                        : std::clamp(2 * chunks_.back().capacity, kFirstChunk, kLargestChunk);
    const std::size_t capacity = std::max(grown, count);  // a larger piece: a chunk of its own
    chunks_.reserve(chunks_.size() + 1);
    chunks_.push_back({NewChunk(capacity), 0, capacity});  // reserved: no throw
  }
  Chunk& chunk = chunks_.back();
  const Position at{static_cast<std::uint32_t>(chunks_.size() - 1),
                    static_cast<std::uint32_t>(chunk.size)};
  if (count > 0) std::memcpy(chunk.data + chunk.size, data, count * sizeof(double));
  chunk.size += count;
  return at;
}

std::uint32_t ChunkedDoubles::Splice(ChunkedDoubles&& later) {
  if (!owns_ || !later.owns_) throw std::logic_error("ChunkedDoubles::Splice: a view's chunks");
  const auto shift = static_cast<std::uint32_t>(chunks_.size());
  chunks_.insert(chunks_.end(), later.chunks_.begin(), later.chunks_.end());
  later.chunks_.clear();
  return shift;
}

}  // namespace nsprc
