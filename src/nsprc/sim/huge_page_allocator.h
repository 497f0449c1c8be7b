#pragma once

#include <cstddef>

namespace nsprc {

// Allocates arrays of 2 MiB or more on huge pages where the system offers them (Linux's
// transparent huge pages, on request): a network's recorded period and its step propagators
// take tens of MB, and touching them 4 KiB at a time costs a page fault each, which on a
// virtual machine is dearer than the integration that writes them.
struct HugePageAllocatorBase {
  static void* Allocate(std::size_t bytes);
  static void Deallocate(void* p) noexcept;
};
template <class T>
struct HugePageAllocator : HugePageAllocatorBase {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(Allocate(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { Deallocate(p); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

}  // namespace nsprc
