#pragma once

// Retargeting a take to a child's proportions (the exaggeration paper's "child walking beside an
// adult"), with three ways of handling the child's shorter stride:
//   naive    — local rotations copied; root translation scaled by the leg-length ratio k, so
//              the child makes the same steps in miniature and falls behind the adult;
//   velocity — the root's horizontal travel scaled by the ratio of usual walking speeds
//              R = v_child / v_adult (default from Froude scaling, R = √k; Alexander 1984,
//              Minetti 2001), which keeps up better but makes the feet slide;
//   sync     — the paper's point: the child's motion is exaggerated with the end-point fit over
//              each step so it covers the adult's path in the same time, then IK keeps its bones
//              rigid and its planted feet still.
//
// Child segment lengths come from ratios to stature (Snyder et al. 1977, UM-HSRI-77-17; NL4
// growth study, Fredriks et al. 2005; adult ratios after Drillis & Contini 1966 in Winter 2009),
// and statures from the CDC 2000 growth charts (boys' medians); see ../shared/ANTHROPOMETRY.md.
// Thigh/shank and upper-arm/forearm splits for children are not published: the child's leg and
// arm lengths are split in the adult's own proportions.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/ik.h"
#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"

namespace trajex::core {

// Body proportions as ratios to stature.
struct BodyProportions {
  double ageYears = 0;  // 0 for an adult
  double statureMetres = 0;
  double head = 0, leg = 0, arm = 0, hand = 0, foot = 0, shoulders = 0, hips = 0, trunk = 0;
};

// Proportions of a boy of the given age (2 to 12, interpolated; 18 and above: adult). Throws
// InputError outside 2..99 years.
BodyProportions childProportions(double ageYears);
// The age whose median stature is `statureMetres` (CDC 2000, 0.865 m at 2 to 1.768 m at 20).
BodyProportions childProportionsForStature(double statureMetres);
BodyProportions adultProportions(double statureMetres);

// Body part a bone belongs to, from its joint names (CMU ASF, cgspeed and Bandai Namco naming).
enum class BodyPart { Trunk, Head, Leg, Foot, Arm, Hand, Shoulders, Hips, Other };
BodyPart bodyPartOf(const Skeleton& skeleton, int joint);  // of the bone ending at `joint`
const char* bodyPartName(BodyPart p);

enum class RetargetMethod { Naive, Velocity, Sync };
using RetargetMethodRow = ChoiceRow<RetargetMethod>;
inline constexpr RetargetMethodRow kRetargetMethods[] = {
    {RetargetMethod::Sync, "sync", "exaggerate the child's steps so it keeps pace (the default)"},
    {RetargetMethod::Velocity, "velocity", "scale the travel by the ratio of usual walking speeds"},
    {RetargetMethod::Naive, "naive", "copy rotations, scale the travel by the leg-length ratio"},
};
template <>
struct Choices<RetargetMethod> {
  static constexpr std::string_view what = "retargeting method";
  static std::span<const RetargetMethodRow> rows() { return kRetargetMethods; }
};

struct RetargetOptions {
  RetargetMethod method = RetargetMethod::Sync;
  double velocityRatio = 0;        // 0: Froude, √(leg ratio)
  double sourceStatureMetres = 0;  // 0: measured from the skeleton's rest pose
};

struct RetargetReport {
  double legRatio = 0;       // child leg length / source leg length
  double velocityRatio = 0;  // used for the root's horizontal travel (velocity method)
  double sourceStature = 0, targetStature = 0;  // metres
  double footSkate = 0;                         // child's, file units per second while in contact
  double sourceFootSkate = 0;
  double progressGapMax = 0;  // largest horizontal distance between the two roots' progress
  double progressGapEnd = 0;  //   and at the last frame (file units)
  double boneLengthError = 0;
};

struct RetargetResult {
  Skeleton skeleton;  // BVH-compatible, child proportions
  Motion motion;
  RetargetReport report;
};

RetargetResult retargetToProportions(const Skeleton& skeleton, const Motion& motion,
                                     const BodyProportions& target,
                                     const RetargetOptions& options = {});

// Retargeting onto another skeleton. Both skeletons are matched through body landmarks (pelvis,
// hips, knees, ankles, toes, spine, chest, neck, head, shoulders, elbows, wrists) found by joint
// name: built-in maps cover CMU ASF, the cgspeed and other CMU BVH conversions and Bandai Namco;
// `jointMap` (source joint name -> target joint name) replaces them. The source's mapped joint
// trajectories, scaled by the ratio of leg lengths about the start point on the ground, are the
// targets of the IK on the other skeleton, starting from its rest pose.
// Throws InputError listing the landmarks that either skeleton lacks.
struct SkeletonRetargetReport {
  std::vector<std::pair<std::string, std::string>> pairs;  // source joint, target joint
  double scale = 1;                                        // target / source leg length
  double trackingRms = 0;                                  // of the mapped joints, target units
  double footSkate = 0;
  double boneLengthError = 0;
  double progressGapEnd = 0;  // how far behind the source's progress the target ends (source units)
};
struct SkeletonRetargetResult {
  Skeleton skeleton;
  Motion motion;
  SkeletonRetargetReport report;
};
// `options.method` acts as for a child: naive scales the whole motion by the leg ratio; velocity
// then moves the travel on by the speed ratio; sync stretches each step so the target covers the
// source's path, with planted feet.
SkeletonRetargetResult retargetToSkeleton(
    const Skeleton& source, const Motion& motion, const Skeleton& target,
    const std::vector<std::pair<std::string, std::string>>& jointMap = {},
    const RetargetOptions& options = {RetargetMethod::Naive, 0, 0});

}  // namespace trajex::core
