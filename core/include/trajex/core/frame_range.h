#pragma once

namespace trajex::core {

// Frames first..last of a take, 0-based and inclusive.
struct FrameRange {
  int first = 0;
  int last = 0;  // inclusive
  int count() const { return last - first + 1; }
};

}  // namespace trajex::core
