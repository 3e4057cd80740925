#pragma once

// The ease every edit, hold and blend in trajex uses.

#include <algorithm>

namespace trajex::core {

// 3u² − 2u³ on u clamped to [0, 1]: 0 to 1 with zero slope at both ends, so what it ramps in or
// out keeps a continuous velocity (C¹).
inline double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

}  // namespace trajex::core
