#pragma once

// Retargeting a take to a child's proportions (the exaggeration paper's "child walking beside an
// adult"). The paper's point: adult motion put on a child's skeleton slides unless the speed of
// travel is reduced by the ratio of usual child/adult walking speeds; to stay in line with the
// adult, the child's motion must be exaggerated instead. The three methods show exactly that:
//   naive    — the adult's local rotations on the child's bones with the adult's horizontal root
//              travel unchanged (its height above the floor scaled by the leg ratio k, so the
//              feet reach the floor): the sliding baseline, the feet skate by about (1 − k) of
//              the walking speed;
//   velocity — dynamic similarity: lengths × k and time × √k (the child steps faster, as
//              children do), i.e. the miniature resampled in time. The child walks at R = √k of
//              the adult's speed, the usual speed of its stature by Froude scaling (equal
//              v²/(gL); Alexander 1984, Am J Phys Anthropol 63:23; Minetti 2001, Nature
//              409:467), which matches the self-selected speeds of children measured by Hausdorff
//              et al. 1999 (J Appl Physiol 86:1040): 1.00 / 1.20 / 1.28 m/s at 105 / 125 / 155 cm
//              against 1.01 / 1.13 / 1.29 predicted. Feet do not slide; the child falls behind.
//              A given velocityRatio R sets the time scale k / R instead.
//   sync     — the child keeps the adult's step timing and place: the miniature is carried along
//              the adult's path and each foot's swing is exaggerated (stretched by the adult's
//              stride, 1/k of the child's own) from one footprint to the next, footprints held
//              still through the adult's stance, the body lowered where the shorter legs need it
//              to reach, and IK keeps the bones rigid.
//
// The child is the same whatever the source: its stature comes from the CDC 2000 growth charts
// (boys' medians) for the age, or is given; its proportions from ratios to stature (Snyder et al.
// 1977, UM-HSRI-77-17; NL4 growth study, Fredriks et al. 2005; adult ratios after Drillis &
// Contini 1966 in Winter 2009); see ../shared/ANTHROPOMETRY.md. Its thigh + shank is Winter's
// adult 0.491 H scaled by the child's leg/H over the adult's (children's thigh/shank and
// upper-arm/forearm splits are not published: each chain is split in the source's proportions),
// the other parts follow their table ratios, and the trunk takes up the rest so that the
// child's standing stature (standingStature) is the table's. The source's own stature is measured
// from the top of its head on the take (sourceStature) and only reported; the motion is scaled by
// k = child thigh + shank / source thigh + shank, measured on the bones, so planted feet stay
// planted.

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
  // Median weight / median stature² of the age (CDC 2000 growth charts; the adult's at 20).
  double bodyMassIndex = 0;
};

// Proportions of a boy of the given age (2 to 12, interpolated; 18 and above: adult). Throws
// InputError outside 2..99 years.
BodyProportions childProportions(double ageYears);
// The age whose median stature is `statureMetres` (CDC 2000, 0.865 m at 2 to 1.768 m at 20).
BodyProportions childProportionsForStature(double statureMetres);
BodyProportions adultProportions(double statureMetres);

// Body part a bone belongs to, from its joint names (CMU ASF, cgspeed and Bandai Namco naming).
enum class BodyPart { Trunk, Head, Leg, Foot, Arm, Hand, Shoulders, Hips, Other };
// The standing stature of a skeleton from its bones, whatever its rest pose: ankle height
// (Winter's 0.039 H) + thigh + shank (mean of both legs) + every bone from the hip joint up to the
// head joint + the head's end site + the head top allowance (0.045 H with a head end site, which
// in CMU and cgspeed skeletons ends at the forehead; 0.16 H without one: the head joint of such
// skeletons, as in Bandai Namco's, sits at the neck). Metres; 0 for a skeleton without legs or
// head.
double standingStature(const Skeleton& skeleton);
// Where that allowance starts: the head's end site if it has one of nonzero length (Bandai
// Namco's head has a zero-length end site at its joint), else the head joint; and the
// allowance itself as a fraction of stature.
bool headTopFromEndSite(const Skeleton& skeleton, int head);
double headTopAllowance(const Skeleton& skeleton, int head);

BodyPart bodyPartOf(const Skeleton& skeleton, int joint);   // of the bone ending at `joint`
std::vector<BodyPart> bodyParts(const Skeleton& skeleton);  // bodyPartOf of every joint
const char* bodyPartName(BodyPart p);

enum class RetargetMethod { Naive, Velocity, Sync };
using RetargetMethodRow = ChoiceRow<RetargetMethod>;
inline constexpr RetargetMethodRow kRetargetMethods[] = {
    {RetargetMethod::Sync, "sync",
     "exaggerate the child's steps so it keeps the adult's step timing and place (the default)"},
    {RetargetMethod::Velocity, "velocity",
     "the child's usual walking speed: lengths x k, time x sqrt(k) (Froude), no sliding"},
    {RetargetMethod::Naive, "naive",
     "copy rotations, keep the adult's travel: the feet slide (the baseline)"},
};
template <>
struct Choices<RetargetMethod> {
  static constexpr std::string_view what = "retargeting method";
  static std::span<const RetargetMethodRow> rows() { return kRetargetMethods; }
};

struct RetargetOptions {
  RetargetMethod method = RetargetMethod::Sync;
  double velocityRatio = 0;        // velocity method: v_child / v_adult; 0: Froude, √k
  double sourceStatureMetres = 0;  // reported source stature; 0: measured from the head top
  // Sync: the frames whose IK is solved (IkOptions::solveOnly), for a preview; empty: all.
  std::vector<FrameRange> solveOnly;
};

// How a take walks: its feet's contacts, compared between the child and the adult. Lengths in
// metres, speeds in metres per second, frames 0-based at the take's frame rate.
struct GaitReport {
  double footSkate = 0;     // mean horizontal speed of planted feet (footSkate), m/s
  double stanceHeight = 0;  // mean height of a planted foot's lowest joint above the floor
  int contactOnsets = 0;    // frames where a foot becomes planted (both feet)
};

struct RetargetReport {
  double legRatio = 0;       // k: child thigh + shank / source thigh + shank
  double velocityRatio = 0;  // child's speed of travel / adult's (velocity: R; naive, sync: 1)
  double timeScale = 1;      // child's duration / adult's (velocity: k / R)
  double sourceStature = 0;  // metres, from the head top on the take (or given)
  double sourceStandingStature = 0;                // metres, standingStature of the source skeleton
  double targetStature = 0;                        // the table's (or given) stature of the child
  double childStandingStature = 0;                 // standingStature of the child skeleton
  double childLegLength = 0, sourceLegLength = 0;  // thigh + shank, metres
  GaitReport child, source;
  // The child's stance feet height above the floor minus k × the adult's (a child's foot joints
  // sit k times lower): how far planted feet hover (+) or sink (−), metres.
  double stanceHover = 0;
  // Contact onsets matched foot by foot to the adult's nearest (the child's frames mapped back
  // through the time scale): how many the adult has that the child lacks or adds, and the
  // largest and mean offset of the matched ones, in frames.
  int onsetsUnmatched = 0;
  double onsetOffsetMaxFrames = 0, onsetOffsetMeanFrames = 0;
  // Horizontal distance between the adult's and the child's progress (the root's, or the joint
  // carrying the travel) at the same time, metres: the largest, at the last frame both have,
  // and 10 s in (−1 when either take is shorter).
  double progressGapMax = 0, progressGapEnd = 0, progressGap10s = -1;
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
// `options.method` onto a skeleton file (not the child's meanings above): naive scales the whole
// motion by the leg ratio, a miniature that falls behind; velocity then moves the travel on by
// the speed ratio; sync stretches each step so the target covers the source's path, with planted
// feet.
SkeletonRetargetResult retargetToSkeleton(
    const Skeleton& source, const Motion& motion, const Skeleton& target,
    const std::vector<std::pair<std::string, std::string>>& jointMap = {},
    const RetargetOptions& options = {RetargetMethod::Naive, 0, 0, {}});

}  // namespace trajex::core
