#pragma once

#include <cstdint>
#include <vector>

namespace nsprc {

// The frozen discrete state sigma of a hybrid model during one integration segment.
struct DiscreteState {
  std::vector<int8_t> side;      // per switching surface: +1 if g >= 0 side, -1 otherwise
  std::vector<uint8_t> sliding;  // per hard wall: 1 while the state slides along it
  std::vector<int> choice;       // per model choice: the selected value (fixed for a run)
  // The switching surface the state slides along (Filippov sliding), or -1. Its side is the one
  // the state came from; the field is the Filippov combination of both sides' (ActiveField).
  int filippov = -1;

  bool Above(int surface) const { return side[surface] > 0; }
  bool Sliding(int wall) const { return sliding[wall] != 0; }
  int Choice(int index) const { return choice[index]; }
  bool SlidingOnSurface() const { return filippov >= 0; }
  // Along a hard wall (not a switching surface).
  bool AnySliding() const {
    for (auto s : sliding) {
      if (s) return true;
    }
    return false;
  }
  friend bool operator==(const DiscreteState&, const DiscreteState&) = default;
};

}  // namespace nsprc
