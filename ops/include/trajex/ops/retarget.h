#pragma once

// Retargeting a take to a child's proportions (the exaggeration paper's child walking beside an
// adult) or onto another skeleton file.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "trajex/core/io/take.h"
#include "trajex/core/retarget.h"

namespace trajex::ops {

struct RetargetRequest {
  // To a child: exactly one of age (years, 2–99) and height (metres, 0.865–1.768), or
  double age = 0, height = 0;
  // onto another skeleton: a .bvh or .asf file, with an optional joint map
  // {"source joint": "target joint", ...}.
  std::string skeletonFile;
  std::string mapFile;
  core::RetargetMethod method = core::RetargetMethod::Sync;
  double velocityRatio = 0;  // 0: Froude
  double sourceHeight = 0;   // metres, reported; 0: measured from the head top
  // A preview: the IK solved only around these frames (core::IkOptions::solveOnly).
  std::optional<core::FrameRange> previewFrames;
  bool toSkeleton() const { return !skeletonFile.empty(); }
};

struct RetargetReport {
  std::string file;
  core::RetargetMethod method = core::RetargetMethod::Sync;
  // Of the result's skeleton: the report's lengths not in metres are in its units.
  double metresPerUnit = 1;
  bool toChild = true;
  double childAge = 0;
  core::RetargetReport child;  // to a child
  std::string targetSkeleton;  // onto a skeleton file
  core::SkeletonRetargetReport skeleton;
};

struct RetargetResult {
  core::Skeleton skeleton;
  core::Motion motion;
  RetargetReport report;
};

RetargetResult retarget(const core::io::Take& take, const RetargetRequest& request);

// A child's proportions for an age or a height (exactly one given), with errors naming the
// option.
core::BodyProportions childProportions(double age, double height);

}  // namespace trajex::ops
