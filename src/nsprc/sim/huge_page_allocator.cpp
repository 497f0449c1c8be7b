#include "nsprc/sim/huge_page_allocator.h"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace nsprc {
namespace {
constexpr std::size_t kHugePage = std::size_t{1} << 21;  // 2 MiB
}  // namespace

void* HugePageAllocatorBase::Allocate(std::size_t bytes) {
  if (bytes < kHugePage) {
    void* p = std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without huge pages, ordinary ones
#endif
  return p;
}

void HugePageAllocatorBase::Deallocate(void* p) noexcept { std::free(p); }

}  // namespace nsprc
