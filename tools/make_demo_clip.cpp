// trajex_make_demo_clip: writes the synthetic walk trajex ships as its demo clip, because real
// CMU takes cannot be redistributed with the project.
//
// The skeleton copies the joint names, nesting and end sites of the cgspeed BVH conversion of
// the CMU database, in CMU length units. Its bones follow the cgspeed proportions, scaled to a
// ~1.7 m walker, with the legs straight down so that zero angles are a natural standing pose.
//
// The motion is a periodic walk. Pelvis, spine, arms and the rolling of each foot (heel
// strike, flat foot, heel rise, push-off on the toes) are angle curves over the stride. Hip
// and knee angles are solved from where the feet are, not drawn as curves: with the root
// advancing at a constant speed, that is what keeps a stance foot from sliding. The stance
// foot is on the ground by construction and a last forward-kinematics pass puts the lowest
// foot point on every frame at y = 0.
//
//   trajex_make_demo_clip OUT.bvh [--seconds S]

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/motion.h"
#include "trajex/core/rotation.h"
#include "trajex/core/skeleton.h"

namespace {

namespace tc = trajex::core;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kMetresPerUnit = 0.0254 / 0.45;
// With its legs straightened, cgspeed's head end site is 1.42 m above the soles; scaled, it
// is at 1.59 m, which makes a walker of about 1.7 m.
constexpr double kScale = 1.12;

constexpr double units(double metres) {
  return metres / kMetresPerUnit;
}

constexpr double kFps = 120.0;
// A 1.35 m stride is about the longest these legs take without walking crouched.
constexpr double kStrideSeconds = 1.08;
constexpr double kSpeed = units(1.25);  // per second
constexpr double kStrideLength = kSpeed * kStrideSeconds;
constexpr double kToeOff = 0.62;                 // stance share of a leg's stride
constexpr double kFootLine = units(0.055);       // |x| of each foot's line: ~11 cm step width
constexpr double kHeelAhead = units(0.30);       // heel ahead of the root at heel strike
constexpr double kSwingClearance = units(0.03);  // lowest foot point at mid-swing

// Joints in the depth-first order of the cgspeed files, so the enum doubles as the joint index.
enum J : int {
  Hips,
  LHipJoint,
  LeftHip,
  LeftKnee,
  LeftAnkle,
  LeftToe,
  RHipJoint,
  RightHip,
  RightKnee,
  RightAnkle,
  RightToe,
  lowerback,
  Chest,
  Chest2,
  lowerneck,
  Neck,
  Head,
  LeftCollar,
  LeftShoulder,
  LeftElbow,
  LeftWrist,
  lhand,
  LFingers,
  LThumb,
  RightCollar,
  RightShoulder,
  RightElbow,
  RightWrist,
  rhand,
  RFingers,
  RThumb,
  kJointCount,
};

struct JointSpec {
  const char* name;
  int parent;
  Vector3d offset;  // cgspeed units before kScale
  bool hasEndSite;
  Vector3d endSite;
};

// Offsets are the cgspeed ones averaged over the two sides so the walker is symmetric. The leg
// bones keep their lengths but hang vertically: cgspeed's rest legs splay outwards by ~20°,
// which would leave a zero-angle pose with the feet 70 cm apart.
const std::array<JointSpec, kJointCount>& jointSpecs() {
  const Vector3d zero = Vector3d::Zero();
  static const std::array<JointSpec, kJointCount> specs{{
      {"Hips", -1, zero, false, zero},
      {"LHipJoint", Hips, zero, false, zero},
      {"LeftHip", LHipJoint, {1.2155, -1.6426, 0.7171}, false, zero},
      {"LeftKnee", LeftHip, {0, -7.2494, 0}, false, zero},
      {"LeftAnkle", LeftKnee, {0, -6.9473, 0}, false, zero},
      {"LeftToe", LeftAnkle, {0, -0.4434, 2.1216}, true, {0, 0, 1.0928}},
      {"RHipJoint", Hips, zero, false, zero},
      {"RightHip", RHipJoint, {-1.2155, -1.6426, 0.7171}, false, zero},
      {"RightKnee", RightHip, {0, -7.2494, 0}, false, zero},
      {"RightAnkle", RightKnee, {0, -6.9473, 0}, false, zero},
      {"RightToe", RightAnkle, {0, -0.4434, 2.1216}, true, {0, 0, 1.0928}},
      {"lowerback", Hips, zero, false, zero},
      {"Chest", lowerback, {0, 1.9866, 0}, false, zero},
      {"Chest2", Chest, {0, 1.9903, 0}, false, zero},
      {"lowerneck", Chest2, zero, false, zero},
      {"Neck", lowerneck, {0, 1.6102, 0.1070}, false, zero},
      {"Head", Neck, {0, 1.5992, 0.0132}, true, {0, 1.6330, 0}},
      {"LeftCollar", Chest2, zero, false, zero},
      {"LeftShoulder", LeftCollar, {2.9454, 1.3935, -0.1219}, false, zero},
      {"LeftElbow", LeftShoulder, {0, -4.3559, 0}, false, zero},
      {"LeftWrist", LeftElbow, {0, -3.3600, 0}, false, zero},
      {"lhand", LeftWrist, zero, false, zero},
      {"LFingers", lhand, {0, -0.6372, 0}, true, {0, -0.5137, 0}},
      {"LThumb", LeftWrist, zero, true, {0, -0.5215, 0.5215}},
      {"RightCollar", Chest2, zero, false, zero},
      {"RightShoulder", RightCollar, {-2.9454, 1.3935, -0.1219}, false, zero},
      {"RightElbow", RightShoulder, {0, -4.3559, 0}, false, zero},
      {"RightWrist", RightElbow, {0, -3.3600, 0}, false, zero},
      {"rhand", RightWrist, zero, false, zero},
      {"RFingers", rhand, {0, -0.6372, 0}, true, {0, -0.5137, 0}},
      {"RThumb", RightWrist, zero, true, {0, -0.5215, 0.5215}},
  }};
  return specs;
}

// Scaled and rounded to 1e-5 so the file's OFFSET lines read like cgspeed's, not like
// 1.3613600000000001. Every use goes through these, so the motion matches the file.
Vector3d scaled(const Vector3d& v) {
  return (kScale * v * 1e5).array().round() / 1e5;
}
Vector3d offsetOf(int joint) {
  return scaled(jointSpecs()[joint].offset);
}
Vector3d endSiteOf(int joint) {
  return scaled(jointSpecs()[joint].endSite);
}

// Foot geometry in the ankle's frame. The skeleton has no heel joint; this point sits level
// with the toe joint, so a foot with both on the ground is flat.
const Vector3d kHeel = scaled(Vector3d(0, -0.4434, -0.9));
const Vector3d kToe = offsetOf(LeftToe);
const Vector3d kToeTip = endSiteOf(LeftToe);
const double kThigh = offsetOf(LeftKnee).norm();
const double kShank = offsetOf(LeftAnkle).norm();

tc::Skeleton makeSkeleton() {
  std::vector<tc::Joint> joints;
  for (int j = 0; j < kJointCount; ++j) {
    const JointSpec& spec = jointSpecs()[j];
    tc::Joint joint;
    joint.name = spec.name;
    joint.parent = spec.parent;
    joint.offset = offsetOf(j);
    if (spec.parent < 0)
      joint.channels = {tc::Channel::Xposition, tc::Channel::Yposition, tc::Channel::Zposition};
    joint.channels.insert(joint.channels.end(),
                          {tc::Channel::Zrotation, tc::Channel::Yrotation, tc::Channel::Xrotation});
    if (spec.hasEndSite) joint.endSite = endSiteOf(j);
    joints.push_back(std::move(joint));
  }
  return tc::Skeleton(std::move(joints),
                      tc::LengthUnit{kMetresPerUnit, true, "CMU units (inches / 0.45)"},
                      tc::AngleUnit::Degrees);
}

struct Key {
  double phase;  // in [0, 1); the first key must be at 0
  double value;
};

// A C1 periodic curve through keyframes, so gait curves can be written as a handful of values
// read off gait-lab plots. The cubic is monotone between keys (Fritsch-Carlson tangents): a
// plain Catmull-Rom would bulge between two equal keys, tipping a flat stance foot.
class PeriodicCurve {
 public:
  explicit PeriodicCurve(std::vector<Key> keys) : keys_(std::move(keys)) {}

  double operator()(double phase) const {
    const double p = phase - std::floor(phase);
    const int n = static_cast<int>(keys_.size());
    int i = 0;
    while (i + 1 < n && keys_[static_cast<std::size_t>(i + 1)].phase <= p) ++i;
    const Key k0 = at(i - 1);
    const Key k1 = at(i);
    const Key k2 = at(i + 1);
    const Key k3 = at(i + 2);
    const double h = k2.phase - k1.phase;
    const double m1 = tangent(k0, k1, k2) * h;
    const double m2 = tangent(k1, k2, k3) * h;
    const double t = (p - k1.phase) / h;
    const double t2 = t * t;
    const double t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * k1.value + (t3 - 2 * t2 + t) * m1 +
           (-2 * t3 + 3 * t2) * k2.value + (t3 - t2) * m2;
  }

 private:
  static double tangent(const Key& a, const Key& b, const Key& c) {
    const double before = (b.value - a.value) / (b.phase - a.phase);
    const double after = (c.value - b.value) / (c.phase - b.phase);
    if (before * after <= 0) return 0;
    const double mean = (c.value - a.value) / (c.phase - a.phase);
    return std::copysign(std::min({std::abs(mean), 3 * std::abs(before), 3 * std::abs(after)}),
                         mean);
  }

  // Key k of the periodic sequence, its phase unwrapped so neighbours across 0 stay ordered.
  Key at(int k) const {
    const int n = static_cast<int>(keys_.size());
    const int turns = k < 0 ? -1 : k / n;
    const Key& key = keys_[static_cast<std::size_t>(k - turns * n)];
    return {key.phase + turns, key.value};
  }

  std::vector<Key> keys_;
};

double fraction(double x) {
  return x - std::floor(x);
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

Quaterniond rotX(double degrees) {
  return tc::axisRotation(tc::Axis::X, tc::degToRad(degrees));
}

// Degrees in, matrix order Z·Y·X like the channels.
Quaterniond zyx(double z, double y, double x) {
  return tc::axisRotation(tc::Axis::Z, tc::degToRad(z)) *
         tc::axisRotation(tc::Axis::Y, tc::degToRad(y)) * rotX(x);
}

// Pitch of a foot against the ground over its leg's stride (degrees, toes up positive; phase
// 0 at heel strike): landing on the heel, flat from 14 % to 34 %, the heel rising until the
// toes leave at kToeOff, toes down early in the swing and up again before the next strike.
// The heel rise is what lets the trailing leg reach its foot while the other heel lands. The
// pitch crosses zero slowly in late swing because the foot's lowest point passes from the toe
// tip to the heel there, and a quick hand-over would jerk the ankle.
const PeriodicCurve& footPitch() {
  static const PeriodicCurve curve{{{0.00, 18},
                                    {0.05, 9},
                                    {0.10, 2},
                                    {0.14, 0},
                                    {0.34, 0},
                                    {0.42, -5},
                                    {0.50, -18},
                                    {0.56, -40},
                                    {0.62, -64},
                                    {0.68, -72},
                                    {0.73, -55},
                                    {0.78, -30},
                                    {0.84, -8},
                                    {0.87, -1},
                                    {0.90, 1},
                                    {0.95, 11}}};
  return curve;
}

// The toes bend to stay flat on the ground while the heel is up, and relax once they are off.
double toeExtension(double legPhase, double pitch) {
  return std::max(0.0, -pitch) * (1 - smoothstep(kToeOff, kToeOff + 0.14, legPhase));
}

Vector3d toeTipOffset(double toeDegrees) {
  return kToe + rotX(-toeDegrees) * kToeTip;
}

// Height of the ankle above the lowest point of a foot with this pitch and toe bend.
double ankleLift(double pitch, double toe) {
  const Quaterniond r = rotX(-pitch);
  return -std::min({(r * kHeel).y(), (r * kToe).y(), (r * toeTipOffset(toe)).y()});
}

struct FootState {
  Vector3d ankle;  // world
  double pitch;
  double toe;
};

// A stance foot rolls over its heel while toes-up and over its toe joint while heel-up; the
// pivot stays where the heel landed at contactZ (and the toe joint, flat-foot distance ahead).
FootState stanceFoot(double legPhase, double side, double contactZ) {
  const double pitch = footPitch()(legPhase);
  const Quaterniond r = rotX(-pitch);
  const Vector3d heel(side * kFootLine, 0, contactZ);
  Vector3d ankle;
  if (pitch >= 0)
    ankle = heel - r * kHeel;
  else
    ankle = heel + Vector3d(0, 0, kToe.z() - kHeel.z()) - r * kToe;
  return {ankle, pitch, toeExtension(legPhase, pitch)};
}

// One leg's foot at stride phase `phase` (not wrapped; 0 = left heel strike). `lead` is the
// phase of the leg's heel strike within the stride, `side` +1 for left (+x), -1 for right.
FootState footAt(double phase, double lead, double side) {
  const double cycles = std::floor(phase - lead);
  const double legPhase = phase - lead - cycles;
  // The root is at kStrideLength · phase, so contacts are one stride apart and kHeelAhead in
  // front of the root at the moment of contact.
  const double contactZ = kStrideLength * (cycles + lead) + kHeelAhead;
  if (legPhase < kToeOff) return stanceFoot(legPhase, side, contactZ);

  // Swing: the ankle travels from its toe-off place to its next heel-strike place along a
  // cubic whose end velocities are the stance ones, so the foot leaves and lands smoothly.
  const double span = 1 - kToeOff;
  const double s = (legPhase - kToeOff) / span;
  constexpr double kStep = 1e-5;
  const FootState off = stanceFoot(kToeOff, side, contactZ);
  const FootState on = stanceFoot(0, side, contactZ + kStrideLength);
  const double v0 =
      (off.ankle.z() - stanceFoot(kToeOff - kStep, side, contactZ).ankle.z()) / kStep * span;
  const double v1 =
      (stanceFoot(kStep, side, contactZ + kStrideLength).ankle.z() - on.ankle.z()) / kStep * span;
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double z = (2 * s3 - 3 * s2 + 1) * off.ankle.z() + (s3 - 2 * s2 + s) * v0 +
                   (-2 * s3 + 3 * s2) * on.ankle.z() + (s3 - s2) * v1;
  const double pitch = footPitch()(legPhase);
  const double toe = toeExtension(legPhase, pitch);
  // The 1.5 power starts the lift with zero vertical speed, as the toes peel off the ground.
  const double clearance = kSwingClearance * std::pow(std::sin(kPi * s), 1.5);
  return {Vector3d(side * kFootLine, clearance + ankleLift(pitch, toe), z), pitch, toe};
}

// Pelvis motion over the stride, phase 0 at the left heel strike; degrees, sway in file
// units. Negative yaw brings the left hip forward as the left leg reaches for its heel strike,
// the roll drops the side of the swinging leg and the sway follows the stance foot.
double pelvisYaw(double phase) {
  return -4.0 * std::cos(2 * kPi * phase);
}
double pelvisRoll(double phase) {
  return 3.5 * std::sin(2 * kPi * (phase + 0.05));
}
double pelvisTilt(double phase) {
  return 1.5 * std::cos(4 * kPi * (phase - 0.45));
}
double pelvisSway(double phase) {
  return units(0.02) * std::sin(2 * kPi * (phase - 0.05));
}

Quaterniond pelvisRotation(double phase) {
  return zyx(pelvisRoll(phase), pelvisYaw(phase), pelvisTilt(phase));
}

Vector3d rootAt(double phase, double height) {
  return {pelvisSway(phase), height, kStrideLength * phase};
}

// Distance from hip to ankle at a knee flexion.
double legSpan(double kneeDegrees) {
  const double c = std::cos(tc::degToRad(kneeDegrees));
  return std::sqrt(kThigh * kThigh + kShank * kShank + 2 * kThigh * kShank * c);
}

// Two-bone leg: hip and knee rotations that put the ankle on foot.ankle with the knee pointing
// ahead, and the ankle rotation that gives the foot its pitch. Writes local rotations from
// `hip` on (hip, knee, ankle, toe).
void solveLeg(const Quaterniond& pelvis, const Vector3d& hipAt, const FootState& foot, int hip,
              std::vector<Quaterniond>& q) {
  const Vector3d toAnkle = foot.ankle - hipAt;
  // An unreachable target straightens the leg; RootHeight keeps that from happening.
  const double d =
      std::clamp(toAnkle.norm(), std::abs(kThigh - kShank) + 1e-9, (kThigh + kShank) * (1 - 1e-9));
  const Vector3d e = toAnkle.normalized();
  const Vector3d hinge = (Vector3d::UnitX() - Vector3d::UnitX().dot(e) * e).normalized();
  const Vector3d ahead = e.cross(hinge);
  const double along = (kThigh * kThigh - kShank * kShank + d * d) / (2 * d);
  const Vector3d knee =
      hipAt + along * e + std::sqrt(std::max(0.0, kThigh * kThigh - along * along)) * ahead;
  const auto frame = [&](const Vector3d& up) {
    Matrix3d m;
    m.col(0) = hinge;
    m.col(1) = up;
    m.col(2) = hinge.cross(up);
    return Quaterniond(m);
  };
  const Quaterniond thigh = frame((hipAt - knee) / kThigh);
  const Quaterniond shank = frame((knee - (hipAt + d * e)) / kShank);
  q[hip] = (pelvis.conjugate() * thigh).normalized();
  q[hip + 1] = (thigh.conjugate() * shank).normalized();
  q[hip + 2] = (shank.conjugate() * rotX(-foot.pitch)).normalized();
  q[hip + 3] = rotX(-foot.toe);
}

// One arm, swinging opposite to the leg on the same side (back at that leg's heel strike,
// forward at the other's), a little behind it.
void poseArm(double legPhase, double side, int shoulder, std::vector<Quaterniond>& q) {
  const double swing = -std::cos(2 * kPi * (legPhase - 0.05));  // +1 forward
  q[shoulder] = zyx(side * 6.0, 0, -(3.0 + 16.0 * swing));
  q[shoulder + 1] = zyx(0, 0, -(20.0 + 8.0 * swing));
}

constexpr double kTrunkLean = 3.0;  // degrees forward

struct Pose {
  std::vector<Quaterniond> rotations;  // local, one per joint
  Vector3d root;
};

constexpr double kLeftLead = 0.0;
constexpr double kRightLead = 0.5;

struct Leg {
  double lead;  // stride phase of its heel strike
  double side;  // +1 left (+x), -1 right
  int hip;
};
constexpr std::array<Leg, 2> kLegs{{{kLeftLead, +1, LeftHip}, {kRightLead, -1, RightHip}}};

// A swing leg that straightens fully before its heel strike snaps its knee through zero
// flexion; keeping a few degrees in hand lets it land with a smooth turn.
constexpr double kSwingKneeMin = 6.0;

// The least knee flexion of a stance leg (degrees; the swing part of the curve is not used):
// the loading-response bend after landing, nearly straight as the body passes over the foot,
// bending for the swing as the heel rises.
const PeriodicCurve& stanceKnee() {
  static const PeriodicCurve curve{
      {{0.00, 5}, {0.12, 15}, {0.25, 8}, {0.38, 5}, {0.48, 6}, {0.55, 14}, {0.62, 30}, {0.70, 5}}};
  return curve;
}

// Root height over the stride: as high as the legs allow, so the vertical bob comes out of the
// leg geometry (low in double support, high over the stance foot). The limit is where each
// stance leg has its stanceKnee bend and the swing leg can still reach its foot.
class RootHeight {
 public:
  RootHeight() : samples_(kSamples) {
    std::vector<double> raw(kSamples);
    for (int k = 0; k < kSamples; ++k) {
      const double phase = double(k) / kSamples;
      double h = std::numeric_limits<double>::infinity();
      for (const Leg& leg : kLegs) {
        const double legPhase = fraction(phase - leg.lead);
        h = std::min(
            h, heightFor(phase, leg, legPhase < kToeOff ? stanceKnee()(legPhase) : kSwingKneeMin));
      }
      raw[static_cast<std::size_t>(k)] = h;
    }
    // The limit has kinks and narrow dips (the swing leg reaching for its landing). A minimum
    // filter and then a blur of no wider support smooth it while staying at or below it.
    constexpr int kRadius = 75;  // 61 ms
    constexpr double kSigma = 30.0;
    const auto wrap = [](int k) {
      return static_cast<std::size_t>((k % kSamples + kSamples) % kSamples);
    };
    std::vector<double> eroded(kSamples);
    for (int k = 0; k < kSamples; ++k) {
      double m = raw[wrap(k)];
      for (int d = -kRadius; d <= kRadius; ++d) m = std::min(m, raw[wrap(k + d)]);
      eroded[wrap(k)] = m;
    }
    for (int k = 0; k < kSamples; ++k) {
      double sum = 0;
      double weights = 0;
      for (int d = -kRadius; d <= kRadius; ++d) {
        const double w = std::exp(-0.5 * d * d / (kSigma * kSigma));
        sum += w * eroded[wrap(k + d)];
        weights += w;
      }
      samples_[wrap(k)] = sum / weights;
    }
  }

  double operator()(double phase) const {
    const double p = fraction(phase) * kSamples;
    const std::size_t i = static_cast<std::size_t>(p) % kSamples;
    const double t = p - std::floor(p);
    return (1 - t) * samples_[i] + t * samples_[(i + 1) % kSamples];
  }

 private:
  static constexpr int kSamples = 1320;  // 1.2 kHz over the stride

  // The root height at which `leg` reaches its ankle with the knee at `flexion` degrees.
  static double heightFor(double phase, const Leg& leg, double flexion) {
    const Quaterniond pelvis = pelvisRotation(phase);
    const Vector3d hipAt = rootAt(phase, 0) + pelvis * offsetOf(leg.hip);
    const Vector3d ankle = footAt(phase, leg.lead, leg.side).ankle;
    const double flat = std::hypot(ankle.x() - hipAt.x(), ankle.z() - hipAt.z());
    const double span = legSpan(flexion);
    return ankle.y() + std::sqrt(std::max(0.0, span * span - flat * flat)) - hipAt.y();
  }

  std::vector<double> samples_;
};

Pose poseAt(double phase, const RootHeight& height) {
  Pose pose{std::vector<Quaterniond>(kJointCount, Quaterniond::Identity()),
            rootAt(phase, height(phase))};
  auto& q = pose.rotations;
  const Quaterniond pelvis = pelvisRotation(phase);
  q[Hips] = pelvis;
  for (const Leg& leg : kLegs)
    solveLeg(pelvis, pose.root + pelvis * offsetOf(leg.hip), footAt(phase, leg.lead, leg.side),
             leg.hip, q);
  // The thorax turns against the pelvis and the neck brings the head back to face ahead; the
  // trunk stays upright against the pelvis roll and tilt.
  const double yaw = pelvisYaw(phase);
  const double roll = pelvisRoll(phase);
  const double tilt = pelvisTilt(phase);
  const double share[3] = {0.4, 0.35, 0.25};
  const int spine[3] = {lowerback, Chest, Chest2};
  for (int i = 0; i < 3; ++i)
    q[spine[i]] = zyx(-roll * share[i], -2.0 * yaw * share[i], (kTrunkLean - tilt) * share[i]);
  q[Neck] = zyx(0, 0.6 * yaw, -0.5 * kTrunkLean);
  q[Head] = zyx(0, 0.4 * yaw, -0.5 * kTrunkLean);
  poseArm(fraction(phase - kLeftLead), +1, LeftShoulder, q);
  poseArm(fraction(phase - kRightLead), -1, RightShoulder, q);
  return pose;
}

tc::Motion buildMotion(const tc::Skeleton& skeleton, const std::vector<Pose>& poses) {
  const std::size_t n = poses.size();
  std::vector<Quaterniond> rotations(kJointCount * n);
  std::vector<Vector3d> translations(kJointCount * n);
  for (std::size_t f = 0; f < n; ++f) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      rotations[j * n + f] = poses[f].rotations[j];
      translations[j * n + f] = skeleton.joint(static_cast<int>(j)).offset;
    }
    translations[f] = poses[f].root;
  }
  return tc::Motion::fromPose(skeleton, 1.0 / kFps, rotations, translations);
}

// Lowest foot point (heel, toe joint, toe tip of either foot) on every frame.
std::vector<double> lowestFootPoint(const tc::Skeleton& skeleton, const tc::Motion& motion) {
  const tc::WorldMotion world = tc::forwardKinematics(skeleton, motion, {.rotations = true});
  const int frames = motion.frameCount();
  std::vector<double> lowest(static_cast<std::size_t>(frames),
                             std::numeric_limits<double>::infinity());
  for (int ankle : {LeftAnkle, RightAnkle}) {
    const int toe = ankle + 1;
    for (int f = 0; f < frames; ++f) {
      const auto rotation = [&](int j) -> const Quaterniond& {
        return world.rotations[static_cast<std::size_t>(j) * frames + f];
      };
      const Vector3d toeAt = world.positions.position(toe, f);
      const double y = std::min({(world.positions.position(ankle, f) + rotation(ankle) * kHeel).y(),
                                 toeAt.y(), (toeAt + rotation(toe) * kToeTip).y()});
      double& slot = lowest[static_cast<std::size_t>(f)];
      slot = std::min(slot, y);
    }
  }
  return lowest;
}

// Rounds the channels to 1e-4 (degrees or units), as CMU files do. writeBvh prints the
// shortest text that reads back exactly, which for the raw doubles is 2.5 times the size and
// full of Euler-decomposition noise such as -3.77e-16.
tc::Motion rounded(const tc::Skeleton& skeleton, const tc::Motion& motion) {
  tc::ChannelMatrix values = motion.channels();
  values = (values.array() * 1e4).round() / 1e4;
  return tc::Motion::fromChannels(skeleton, motion.frameTime(), std::move(values));
}

int usage(std::FILE* to = stderr) {
  std::fputs("usage: trajex_make_demo_clip OUT.bvh [--seconds S]   (default 8 s, 120 fps)\n", to);
  return to == stderr ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  double seconds = 8.0;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--seconds") {
      if (++i >= argc) return usage();
      const std::string_view value = argv[i];
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), seconds);
      if (ec != std::errc() || end != value.data() + value.size() || !std::isfinite(seconds) ||
          seconds <= 0 || seconds > 3600) {
        std::fputs("trajex_make_demo_clip: --seconds needs a number in (0, 3600]\n", stderr);
        return 2;
      }
    } else if (arg == "-h" || arg == "--help") {
      return usage(stdout);
    } else if (!arg.empty() && arg[0] == '-') {
      return usage();
    } else if (out.empty()) {
      out = arg;
    } else {
      return usage();
    }
  }
  if (out.empty()) return usage();

  try {
    const tc::Skeleton skeleton = makeSkeleton();
    const RootHeight height;
    const int frames = std::max(2, static_cast<int>(std::lround(seconds * kFps)));
    std::vector<Pose> poses;
    poses.reserve(static_cast<std::size_t>(frames));
    for (int f = 0; f < frames; ++f) poses.push_back(poseAt(f / kFps / kStrideSeconds, height));

    // The feet are grounded by construction; this pass makes it hold for the rotations as
    // written (after the Euler round trip) and catches a leg that could not reach its foot.
    const std::vector<double> lowest = lowestFootPoint(skeleton, buildMotion(skeleton, poses));
    double correction = 0;
    for (std::size_t f = 0; f < poses.size(); ++f) {
      poses[f].root.y() -= lowest[f];
      correction = std::max(correction, std::abs(lowest[f]));
    }
    const tc::Motion motion = rounded(skeleton, buildMotion(skeleton, poses));
    tc::io::writeBvh(out, skeleton, motion);

    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (const Pose& pose : poses) {
      low = std::min(low, pose.root.y());
      high = std::max(high, pose.root.y());
    }
    std::printf(
        "wrote %s: %d frames at %.0f fps (%.3f s); speed %.3f m/s, stride %.3f m in %.2f s, "
        "hips %.3f-%.3f m high, grounding correction <= %.2f mm\n",
        out.c_str(), frames, kFps, frames / kFps, kSpeed * kMetresPerUnit,
        kStrideLength * kMetresPerUnit, kStrideSeconds, low * kMetresPerUnit, high * kMetresPerUnit,
        correction * kMetresPerUnit * 1000);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trajex_make_demo_clip: %s\n", e.what());
    return 1;
  }
}
