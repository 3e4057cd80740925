#pragma once

// Colours trajex draws with, chosen to stay apart for colour-blind viewers (Okabe & Ito 2008)
// and to leave blue and red to the start and end ghosts, as in the exaggeration paper's figure.

#include <array>

namespace trajex::vis {

using Rgb = std::array<double, 3>;  // 0..1

// One colour per character, cycling.
Rgb characterColor(int index);

inline constexpr Rgb kStartGhost{0.20, 0.40, 0.95};
inline constexpr Rgb kEndGhost{0.90, 0.15, 0.15};
inline constexpr Rgb kOriginalTrajectory{0.25, 0.25, 0.25};
// The reference skeleton, drawn see-through (half its pixels) so it reads as a light grey.
inline constexpr Rgb kReferenceSkeleton{0.5, 0.5, 0.5};
inline constexpr Rgb kTargetMarker{0.90, 0.15, 0.15};
// A cut of a label file (the ground truth a segmentation is scored against), next to the red
// dashed cuts found.
inline constexpr Rgb kLabelCut{0.00, 0.55, 0.30};
inline constexpr Rgb kBackgroundTop{0.80, 0.84, 0.90};
inline constexpr Rgb kBackgroundBottom{0.97, 0.97, 0.97};

}  // namespace trajex::vis
