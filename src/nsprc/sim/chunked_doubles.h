#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace nsprc {

// An append-only array of doubles in chunks that never move, for records of tens of MB (a
// network's recorded period, its step propagators): one growing array would copy the whole
// record at every doubling. Chunks double from 64 KiB to 2 MiB; those of 2 MiB sit on huge pages
// where the system offers them, and go back to a process-wide pool (up to 256 MB) when freed, for
// the next record: on a virtual machine the first touch of fresh memory costs more than the
// integration that writes it (30 MB: 70 ms in 4 KiB pages, 3 ms reused).
class ChunkedDoubles {
 public:
  struct Position {
    std::uint32_t chunk = 0, offset = 0;
  };

  ChunkedDoubles() = default;
  // A read-only view of `owner`'s doubles so far, which it does not free: `owner` must outlive it
  // (it may grow meanwhile; its chunks never move). Its copies own theirs.
  static ChunkedDoubles ViewOf(const ChunkedDoubles& owner);
  ChunkedDoubles(const ChunkedDoubles& other);
  ChunkedDoubles& operator=(const ChunkedDoubles& other);
  ChunkedDoubles(ChunkedDoubles&& other) noexcept;
  ChunkedDoubles& operator=(ChunkedDoubles&& other) noexcept;
  ~ChunkedDoubles();

  // Appends `count` doubles, kept together in one chunk.
  Position Append(const double* data, std::size_t count);
  const double* At(Position p) const { return chunks_[p.chunk].data + p.offset; }
  // Moves the chunks of `later` behind these; returns how far their chunk numbers moved.
  std::uint32_t Splice(ChunkedDoubles&& later);
  bool empty() const { return chunks_.empty(); }

 private:
  struct Chunk {
    double* data = nullptr;
    std::size_t size = 0, capacity = 0;
  };
  void Release() noexcept;

  std::vector<Chunk> chunks_;
  bool owns_ = true;
};

}  // namespace nsprc
