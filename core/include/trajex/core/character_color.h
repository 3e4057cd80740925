#pragma once

// The colour of each character, the same in trajex's renders (trajex::vis) and in its glTF
// figures: Okabe & Ito's (2008) palette, which stays apart for colour-blind viewers, without
// plain blue and red (left to the start and end ghosts, as in the exaggeration paper's figure).

#include <array>

namespace trajex::core {

using Rgb = std::array<double, 3>;  // sRGB, 0..1

// One colour per character, cycling: orange, bluish green, reddish purple, yellow, sky blue.
inline Rgb characterColor(int index) {
  constexpr Rgb colors[] = {{0.90, 0.62, 0.00},
                            {0.00, 0.62, 0.45},
                            {0.80, 0.47, 0.65},
                            {0.94, 0.89, 0.26},
                            {0.34, 0.71, 0.91}};
  constexpr int n = static_cast<int>(sizeof(colors) / sizeof(colors[0]));
  return colors[((index % n) + n) % n];
}

}  // namespace trajex::core
