#pragma once

// What one build of a scene produces and what the Segments panel edits, as plain data: no Qt,
// so the Qt-free code (scene_edits.h) and, later, trajex::ops can take and return them.

#include <optional>
#include <string>
#include <vector>

#include "trajex/core/io/take.h"
#include "trajex/core/trajectories.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::gui {

struct BuiltCharacter {
  std::string name;
  core::io::Take take;           // after retargeting/exaggeration and placement
  core::Trajectories positions;  // of `take`
  std::string summary;
};

// Everything one build produces.
struct Build {
  std::vector<BuiltCharacter> characters;
  // The first character before any filter (BVH layout, unplaced) and, when it is exaggerated,
  // the filtered trajectories the IK followed: the plots compare them.
  core::io::Take primary;
  core::Trajectories primaryPositions;
  std::optional<core::Trajectories> filterTargets;
  std::optional<core::BoneLengthSignals> bonesBeforeIk, bonesAfterIk;
  // With filterTargets: primaryPositions placed as the scene places the first character, the
  // original the 3D view draws under the result.
  std::optional<core::Trajectories> primaryPlaced;
  double seconds = 0;  // how long the build took
  // A preview: the characters built again solved over the frames around the one on screen
  // (their last result shown elsewhere), or the last build with the characters moved to their
  // new places; the whole build follows.
  bool preview = false;
};

struct SegmentEntry {
  int first = 0, last = 0;  // 0-based, inclusive
  std::string label;
  bool operator==(const SegmentEntry&) const = default;
};

}  // namespace trajex::gui
