#include "trajex/body/body_builder.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkTriangleFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "trajex/core/error.h"
#include "trajex/core/joint_names.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/motion.h"
#include "trajex/core/retarget.h"

namespace trajex::body {

namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Segment masses as fractions of body mass and densities (kg/m³): Dempster 1955 via Winter
// 2009, Table 4.1.
struct SegmentMass {
  double fraction, density;
};
constexpr SegmentMass kThigh{0.100, 1050}, kShank{0.0465, 1090}, kUpperArm{0.028, 1070},
    kForearm{0.016, 1130}, kTrunk{0.497, 1030};
// Far radius / near radius of the first segment of each limb (a chosen shape).
constexpr double kThighTaper = 0.65, kUpperArmTaper = 0.8;
// Head ellipsoid: length (front to back) and breadth over head height (chosen).
constexpr double kHeadLength = 0.86, kHeadBreadth = 0.72;
// Chest width over biacromial breadth; neck radius over head height (chosen).
constexpr double kChestOfShoulders = 0.9, kNeckOfHead = 0.25;
// Grid spacing, smooth-union width and weight-blending width as fractions of stature.
constexpr double kGridOfStature = 0.01, kBlendOfStature = 0.012, kWeightOfStature = 0.04;
// How many bones apart two joints sharing a vertex may be (thigh and trunk: 2; one thigh and the
// other: 4).
constexpr int kWeightHops = 3;

// One piece of the body: a round cone from a (radius ra) to b (radius rb); with squash < 1 an
// elliptic one (its section `squash` as deep as wide, `lateral` the wide axis); or an ellipsoid
// centred at a with semi-axes `radii` along (lateral, up, front).
struct Piece {
  enum class Kind { Cone, Ellipsoid } kind = Kind::Cone;
  Vector3d a = Vector3d::Zero(), b = Vector3d::Zero();
  double ra = 0, rb = 0;
  double squash = 1;
  Vector3d lateral = Vector3d::UnitX();
  Vector3d up = Vector3d::UnitY();
  Vector3d radii = Vector3d::Ones();
  int joint = 0;  // the joint it moves with
  Vector3d lo = Vector3d::Zero(), hi = Vector3d::Zero();
};

// Signed distance to a round cone (exact; after Quílez).
double roundCone(const Vector3d& p, const Vector3d& a, const Vector3d& b, double r1, double r2) {
  const Vector3d ba = b - a;
  const double l2 = ba.squaredNorm();
  if (l2 < 1e-18) return (p - a).norm() - std::max(r1, r2);
  const double rr = r1 - r2;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vector3d pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1 : rr < 0 ? -1 : 0) * rr * rr * x2;
  if ((z > 0 ? 1 : z < 0 ? -1 : 0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if ((y > 0 ? 1 : y < 0 ? -1 : 0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

double distanceTo(const Piece& s, const Vector3d& p) {
  if (s.kind == Piece::Kind::Ellipsoid) {
    const Vector3d front = s.lateral.cross(s.up);
    const Vector3d q(s.lateral.dot(p - s.a), s.up.dot(p - s.a), front.dot(p - s.a));
    // A bound of the distance, exact on the surface (Quílez).
    const double k0 = q.cwiseQuotient(s.radii).norm();
    const double k1 = q.cwiseQuotient(s.radii.cwiseProduct(s.radii)).norm();
    return k1 > 0 ? k0 * (k0 - 1) / k1 : -s.radii.minCoeff();
  }
  if (s.squash >= 1) return roundCone(p, s.a, s.b, s.ra, s.rb);
  // The wide axis shrunk to the depth: the section becomes round; distances along it shrink by
  // `squash`, which moves no point of the surface.
  const Vector3d pa = p - s.a;
  const Vector3d q = pa - (1 - s.squash) * s.lateral.dot(pa) * s.lateral;
  return roundCone(s.a + q, s.a, s.b, s.ra * s.squash, s.rb * s.squash) / s.squash;
}

void bound(Piece& s) {
  if (s.kind == Piece::Kind::Ellipsoid) {
    const double r = s.radii.maxCoeff();
    s.lo = s.a.array() - r;
    s.hi = s.a.array() + r;
    return;
  }
  s.lo = s.a.cwiseMin(s.b).array() - std::max(s.ra, s.rb);
  s.hi = s.a.cwiseMax(s.b).array() + std::max(s.ra, s.rb);
}

// Polynomial smooth minimum: the union of two surfaces rounded over a width k.
double smoothMin(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// The far radius of a segment starting at radius `near` whose mean section is `area`
// (a frustum: area = π (r₁² + r₁r₂ + r₂²) / 3), kept within 0.4 … 1.2 of `near`.
double farRadius(double nearRadius, double area) {
  const double c = 3 * area / kPi;
  const double r =
      (-nearRadius + std::sqrt(std::max(0.0, 4 * c - 3 * nearRadius * nearRadius))) / 2;
  return std::clamp(r, 0.4 * nearRadius, 1.2 * nearRadius);
}

double meanArea(const SegmentMass& m, double bodyMass, double length) {
  return m.fraction * bodyMass / (m.density * std::max(length, 1e-3));
}

struct Rest {
  std::vector<Vector3d> joint;    // metres
  std::vector<Vector3d> endSite;  // metres; per joint, NaN without one
  // Per joint, the turn (world axes) from the pose of `channels` to this one.
  std::vector<Eigen::Quaterniond> turn;
  core::ChannelMatrix channels;  // one frame: the pose before the turns
};

bool isAncestor(const core::Skeleton& s, int ancestor, int j) {
  for (int a = j; a >= 0; a = s.parent(a))
    if (a == ancestor) return true;
  return false;
}

// Turns joint `top` and everything below it by q about the joint.
void turnSubtree(const core::Skeleton& s, Rest& pose, int top, const Eigen::Quaterniond& q) {
  const Vector3d pivot = pose.joint[top];
  for (int j = top; j < s.jointCount(); ++j) {
    if (!isAncestor(s, top, j)) continue;
    pose.joint[j] = pivot + q * (pose.joint[j] - pivot);
    if (!std::isnan(pose.endSite[j].x())) pose.endSite[j] = pivot + q * (pose.endSite[j] - pivot);
    pose.turn[j] = (q * pose.turn[j]).normalized();
  }
}

// Points the bone from `from` to `to` along `direction`, turning the subtree at `from`.
void aim(const core::Skeleton& s, Rest& pose, int from, int to, const Vector3d& direction) {
  const Vector3d bone = pose.joint[to] - pose.joint[from];
  if (bone.norm() < 1e-9) return;
  turnSubtree(s, pose, from, Eigen::Quaterniond::FromTwoVectors(bone, direction));
}

// One frame of channels with every rotation 0 and the translations of `frame` (0 when it is
// empty or not of this skeleton).
core::ChannelMatrix restChannels(const core::Skeleton& s, const std::vector<double>& frame) {
  core::ChannelMatrix out = core::ChannelMatrix::Zero(1, s.channelCount());
  if (static_cast<int>(frame.size()) != s.channelCount()) return out;
  for (int j = 0; j < s.jointCount(); ++j) {
    const auto& channels = s.joint(j).channels;
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (channels[c] == core::Channel::Xposition || channels[c] == core::Channel::Yposition ||
          channels[c] == core::Channel::Zposition) {
        const int column = s.channelOffset(j) + static_cast<int>(c);
        out(0, column) = frame[column];
      }
  }
  return out;
}

// The joints' world positions (metres) for one frame of channels.
std::vector<Vector3d> jointsAt(const core::Skeleton& s, const core::ChannelMatrix& channels) {
  const core::Motion motion = core::Motion::fromChannels(s, 1.0 / 120, channels);
  const core::Trajectories p = core::jointPositions(s, motion);
  std::vector<Vector3d> out;
  for (int j = 0; j < s.jointCount(); ++j)
    out.push_back(p.position(j, 0) * s.lengthUnit().metresPerUnit);
  return out;
}

// The channels of the pose a body starts from: every rotation 0 (the skeleton's rest pose, a T
// or arms at the sides in the files trajex reads) when that stands the body up, head above
// pelvis; otherwise the whole first frame (a Bandai Namco BVH's offsets are in joint axes that
// only its rotations stand upright).
core::ChannelMatrix startChannels(const core::Skeleton& s, const std::vector<double>& frame) {
  core::ChannelMatrix rest = restChannels(s, frame);
  const auto pelvis = core::landmarkJoint(s, "pelvis"), head = core::landmarkJoint(s, "head");
  if (!pelvis || !head || static_cast<int>(frame.size()) != s.channelCount()) return rest;
  const std::vector<Vector3d> joints = jointsAt(s, rest);
  const Vector3d up = joints[*head] - joints[*pelvis];
  if (up.norm() > 0 && up.normalized().y() > 0.8) return rest;
  core::ChannelMatrix whole(1, s.channelCount());
  for (int c = 0; c < s.channelCount(); ++c) whole(0, c) = frame[c];
  return whole;
}

// The pose a body is built in: the start pose (startChannels) with the arms down and out at 45°
// and straight, the legs straight and a little apart, whatever the file's rest pose is (a T, or
// arms at the sides): limbs that touch the trunk there would be joined to it by the surface and
// drag it along when they move.
Rest bodyPose(const core::Skeleton& s, const std::vector<double>& channels) {
  const double m = s.lengthUnit().metresPerUnit;
  Rest pose;
  pose.channels = startChannels(s, channels);
  const core::Motion motion = core::Motion::fromChannels(s, 1.0 / 120, pose.channels);
  const core::WorldMotion world = core::forwardKinematics(s, motion, {.rotations = true});
  const core::Trajectories ends = core::endSitePositions(s, motion, world);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pose.endSite.assign(s.jointCount(), Vector3d::Constant(nan));
  pose.turn.assign(s.jointCount(), Eigen::Quaterniond::Identity());
  int e = 0;
  for (int j = 0; j < s.jointCount(); ++j) {
    pose.joint.push_back(world.positions.position(j, 0) * m);
    if (s.joint(j).endSite) pose.endSite[j] = ends.position(e++, 0) * m;
  }
  const auto leftHip = core::landmarkJoint(s, "left hip");
  const auto rightHip = core::landmarkJoint(s, "right hip");
  if (!leftHip || !rightHip) return pose;
  Vector3d lateral = pose.joint[*leftHip] - pose.joint[*rightHip];
  lateral.y() = 0;
  if (lateral.norm() < 1e-9) return pose;
  lateral.normalize();
  const Vector3d up = Vector3d::UnitY();
  for (const auto& [side, sign] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    const std::string l(side);
    const auto hip = core::landmarkJoint(s, l + " hip"), knee = core::landmarkJoint(s, l + " knee"),
               ankle = core::landmarkJoint(s, l + " ankle");
    if (hip && knee && ankle) {
      const Vector3d leg = (-up + 0.1 * sign * lateral).normalized();
      aim(s, pose, *hip, *knee, leg);
      aim(s, pose, *knee, *ankle, leg);
    }
    const auto shoulder = core::landmarkJoint(s, l + " shoulder"),
               elbow = core::landmarkJoint(s, l + " elbow"),
               wrist = core::landmarkJoint(s, l + " wrist");
    if (shoulder && elbow && wrist) {
      const Vector3d arm = (sign * lateral - up).normalized();
      aim(s, pose, *shoulder, *elbow, arm);
      aim(s, pose, *elbow, *wrist, arm);
      for (int c : s.children(*wrist)) {
        aim(s, pose, *wrist, c, arm);
        break;
      }
    }
  }
  return pose;
}

// Joints strictly below `from` down to `to` (to included), top first.
std::vector<int> path(const core::Skeleton& s, int from, int to) {
  std::vector<int> out;
  for (int j = to; j >= 0 && j != from; j = s.parent(j)) out.push_back(j);
  std::reverse(out.begin(), out.end());
  return out;
}

int need(const core::Skeleton& s, std::string_view landmark) {
  const auto j = core::landmarkJoint(s, landmark);
  if (!j)
    throw core::InputError("body", 0,
                           "the skeleton has no joint trajex reads as the " +
                               std::string(landmark) + "; a body needs legs, arms and a head");
  return *j;
}

class Builder {
 public:
  Builder(const core::Skeleton& s, const BodyShape& shape)
      : s_(s), rest_(bodyPose(s, shape.frame)) {
    if (shape.ageYears != 0 && !(shape.ageYears >= 2 && shape.ageYears <= 99))
      throw core::InputError("--age", 0, "a body's age is 0 (adult) or 2 to 99 years");
    stature_ = core::standingStature(s);
    if (!(stature_ > 0))
      throw core::InputError("body", 0, "the skeleton has no legs and head to measure it by");
    Vector3d lo = rest_.joint[0], hi = lo;
    for (const Vector3d& p : rest_.joint) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if ((hi - lo).maxCoeff() < 0.3 * stature_)
      throw core::InputError("body", 0,
                             "the skeleton's joints nearly coincide with every channel 0 (its "
                             "translation channels place them): give the take's first frame");
    const auto pelvis = core::landmarkJoint(s, "pelvis"), head = core::landmarkJoint(s, "head");
    if (pelvis && head && !((rest_.joint[*head] - rest_.joint[*pelvis]).normalized().y() > 0.5))
      throw core::InputError("body", 0,
                             "the skeleton does not stand upright (+Y) with its rotations at 0 or "
                             "on the take's first frame");
    proportions_ = shape.ageYears > 0 ? core::childProportions(shape.ageYears)
                                      : core::adultProportions(stature_);
    mass_ = proportions_.bodyMassIndex * stature_ * stature_;
    owned_.assign(s.jointCount(), false);
  }

  double stature() const { return stature_; }
  double mass() const { return mass_; }
  const Rest& pose() const { return rest_; }
  const std::vector<Piece>& pieces() const { return pieces_; }

  void addLimbs() {
    for (const char* side : {"left", "right"}) {
      const std::string l(side);
      const int hip = need(s_, l + " hip"), knee = need(s_, l + " knee"),
                ankle = need(s_, l + " ankle");
      const int shoulder = need(s_, l + " shoulder"), elbow = need(s_, l + " elbow"),
                wrist = need(s_, l + " wrist");
      const double thigh = length(hip, knee), shank = length(knee, ankle);
      const double hipR = std::sqrt(3 * meanArea(kThigh, mass_, thigh) /
                                    (kPi * (1 + kThighTaper + kThighTaper * kThighTaper)));
      const double kneeR = kThighTaper * hipR;
      const double ankleR = farRadius(kneeR, meanArea(kShank, mass_, shank));
      chain(hip, knee, hipR, kneeR);
      chain(knee, ankle, kneeR, ankleR);
      const double upper = length(shoulder, elbow), fore = length(elbow, wrist);
      const double shoulderR =
          std::sqrt(3 * meanArea(kUpperArm, mass_, upper) /
                    (kPi * (1 + kUpperArmTaper + kUpperArmTaper * kUpperArmTaper)));
      const double elbowR = kUpperArmTaper * shoulderR;
      const double wristR = farRadius(elbowR, meanArea(kForearm, mass_, fore));
      chain(shoulder, elbow, shoulderR, elbowR);
      chain(elbow, wrist, elbowR, wristR);
      // Feet and hands: every bone and end site below the ankle and the wrist, tapering.
      extremity(ankle, 1.15 * ankleR, 0.7);
      extremity(wrist, 0.9 * wristR, 0.75);
      // Hips and shoulders: the bones up to the hip and shoulder joints.
      girdle(hip, hipR * 0.95, hipR * 0.95, true);
      girdle(shoulder, shoulderR * 1.1, shoulderR * 1.15, false);
    }
  }

  void addTrunkAndHead() {
    const int pelvis = need(s_, "pelvis"), neck = need(s_, "neck"), head = need(s_, "head");
    const int chest = core::landmarkJoint(s_, "chest").value_or(neck);
    Vector3d lateral = rest_.joint[need(s_, "left hip")] - rest_.joint[need(s_, "right hip")];
    lateral = lateral.norm() > 0 ? lateral.normalized() : Vector3d::UnitX();
    const double hipWidth = 0.9 * proportions_.hips * stature_;
    const double chestWidth = kChestOfShoulders * proportions_.shoulders * stature_;
    const double bottom = rest_.joint[pelvis].y(), middle = rest_.joint[chest].y(),
                 top = rest_.joint[neck].y();
    auto width = [&](const Vector3d& p) {
      const double y = p.y();
      if (y <= middle)
        return hipWidth + (chestWidth - hipWidth) *
                              std::clamp((y - bottom) / std::max(middle - bottom, 1e-6), 0.0, 1.0);
      return chestWidth + (0.75 * chestWidth - chestWidth) *
                              std::clamp((y - middle) / std::max(top - middle, 1e-6), 0.0, 1.0);
    };
    std::vector<int> spine = path(s_, pelvis, neck);
    double trunkLength = 0, meanWidth = 0;
    for (int j : spine) {
      const double l = length(s_.parent(j), j);
      trunkLength += l;
      meanWidth += l * 0.5 * (width(rest_.joint[s_.parent(j)]) + width(rest_.joint[j]));
    }
    meanWidth /= std::max(trunkLength, 1e-6);
    const double area = meanArea(kTrunk, mass_, trunkLength);
    const double squash = std::clamp(area / (kPi / 4 * meanWidth * meanWidth), 0.5, 1.0);
    for (int j : spine) {
      const int p = s_.parent(j);
      Piece piece;
      piece.a = rest_.joint[p];
      piece.b = rest_.joint[j];
      piece.ra = width(piece.a) / 2;
      piece.rb = width(piece.b) / 2;
      piece.squash = squash;
      const Vector3d axis = (piece.b - piece.a).normalized();
      Vector3d side = lateral - lateral.dot(axis) * axis;
      piece.lateral = side.norm() > 1e-6 ? side.normalized() : lateral;
      piece.joint = p;
      add(piece, j);
    }
    // Neck: the bones from the neck joint up to the head joint.
    const double headHeight = proportions_.head * stature_;
    const double neckR = kNeckOfHead * headHeight;
    for (int j : path(s_, neck, head)) cone(s_.parent(j), j, neckR, neckR);
    // Head: its top at the stature's allowance above the end site (or joint), as
    // core::standingStature measures it.
    // Up is the end site's direction, or without one the bone into the head (a Bandai Namco
    // head joint sits on top of the neck, its end site of zero length at the joint).
    const bool fromEndSite = core::headTopFromEndSite(s_, head);
    const Vector3d base = fromEndSite ? rest_.endSite[head] : rest_.joint[head];
    const int below = fromEndSite ? head : s_.parent(head);
    const Vector3d along = below >= 0 ? Vector3d(base - rest_.joint[below]) : Vector3d::Zero();
    const Vector3d up = along.norm() > 1e-9 ? along.normalized() : Vector3d::UnitY();
    const Vector3d vertex = base + up * core::headTopAllowance(s_, head) * stature_;
    Piece skull;
    skull.kind = Piece::Kind::Ellipsoid;
    skull.a = vertex - up * headHeight / 2;
    skull.up = up;
    Vector3d side = lateral - lateral.dot(up) * up;
    skull.lateral = side.norm() > 1e-6 ? side.normalized() : Vector3d::UnitX();
    skull.radii = Vector3d(kHeadBreadth, 1, kHeadLength) * headHeight / 2;
    skull.joint = head;
    add(skull, head);
    // From the head joint to the skull's bottom, so the neck reaches it.
    cone(head, -1, neckR, neckR, skull.a - up * headHeight * 0.25);
    // Anything else the skeleton has below the pelvis joint (e.g. a second spine branch): a thin
    // rod. Links into the pelvis from above it (a Bandai Namco root on the floor) are no part of
    // the body.
    for (int j = 0; j < s_.jointCount(); ++j)
      if (s_.parent(j) >= 0 && !owned_[j] && isAncestor(s_, pelvis, s_.parent(j)) &&
          length(s_.parent(j), j) > 1e-3)
        cone(s_.parent(j), j, 0.5 * neckR, 0.5 * neckR);
  }

 private:
  double length(int from, int to) const { return (rest_.joint[to] - rest_.joint[from]).norm(); }

  void add(Piece piece, int endJoint) {
    bound(piece);
    pieces_.push_back(piece);
    if (endJoint >= 0) owned_[endJoint] = true;
  }

  // A round cone along bone parent(j) → j (or from joint `from` to `to` when j is −1).
  void cone(int from, int j, double ra, double rb, std::optional<Vector3d> to = {}) {
    Piece piece;
    piece.a = rest_.joint[from];
    piece.b = to ? *to : rest_.joint[j];
    piece.ra = ra;
    piece.rb = rb;
    piece.joint = from;
    add(piece, j);
  }

  // The bones from landmark joint `from` down to `to`, radii interpolated along the way.
  void chain(int from, int to, double ra, double rb) {
    const Vector3d a = rest_.joint[from], b = rest_.joint[to];
    const double l2 = std::max((b - a).squaredNorm(), 1e-12);
    auto radius = [&](const Vector3d& p) {
      return ra + (rb - ra) * std::clamp((p - a).dot(b - a) / l2, 0.0, 1.0);
    };
    for (int j : path(s_, from, to)) {
      const int p = s_.parent(j);
      if (length(p, j) > 1e-4) cone(p, j, radius(rest_.joint[p]), radius(rest_.joint[j]));
      owned_[j] = true;
    }
  }

  // Every bone and end site below `top`, each `taper` of its start radius at its end.
  void extremity(int top, double radius, double taper) {
    std::vector<double> start(s_.jointCount(), radius);
    for (int j = top + 1; j < s_.jointCount(); ++j) {
      if (!isAncestor(s_, top, j)) continue;
      const int p = s_.parent(j);
      double r = start[p];
      if (core::nameHasAny(s_.name(j), {"thumb"})) r *= 0.55;
      start[j] = r * taper;
      if (length(p, j) > 1e-4) cone(p, j, r, r * taper);
      owned_[j] = true;
    }
    for (int j = top; j < s_.jointCount(); ++j)
      if ((j == top || isAncestor(s_, top, j)) && !std::isnan(rest_.endSite[j].x())) {
        Piece piece;
        piece.a = rest_.joint[j];
        piece.b = rest_.endSite[j];
        piece.ra = start[j];
        piece.rb = start[j] * taper;
        piece.joint = j;
        add(piece, -1);
      }
  }

  // The bones above `joint` up to the nearest joint with several children (pelvis, chest).
  // With `rigid`, they move with that joint: a hip bone's own rotation (a BVH's LHipJoint) is
  // the pelvis's business, and its twist, which positions do not show, would swing the hips.
  void girdle(int joint, double innerRadius, double outerRadius, bool rigid) {
    std::vector<int> chain;
    int top = joint;
    for (int j = joint; s_.parent(j) >= 0; j = s_.parent(j)) {
      chain.push_back(j);
      top = s_.parent(j);
      if (s_.children(top).size() > 1) break;
    }
    for (int j : chain) {
      const int p = s_.parent(j);
      if (length(p, j) > 1e-4) {
        cone(p, j, innerRadius, outerRadius);
        if (rigid) pieces_.back().joint = top;
      }
      owned_[j] = true;
    }
  }

  const core::Skeleton& s_;
  Rest rest_;
  double stature_ = 0, mass_ = 0;
  core::BodyProportions proportions_;
  std::vector<bool> owned_;
  std::vector<Piece> pieces_;
};

// The sampled smooth union of the pieces: negative inside.
vtkNew<vtkImageData> sampleField(const std::vector<Piece>& pieces, double spacing, double blend) {
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::max());
  Vector3d hi = -lo;
  for (const Piece& s : pieces) {
    lo = lo.cwiseMin(s.lo);
    hi = hi.cwiseMax(s.hi);
  }
  lo.array() -= 3 * spacing + blend;
  hi.array() += 3 * spacing + blend;
  const Eigen::Vector3i dims = ((hi - lo) / spacing).array().ceil().cast<int>() + 1;
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims.x(), dims.y(), dims.z());
  image->SetSpacing(spacing, spacing, spacing);
  image->SetOrigin(lo.x(), lo.y(), lo.z());
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* field = static_cast<float*>(image->GetScalarPointer());
  // Far from every piece the value only has to be positive.
  const float far = static_cast<float>(4 * spacing + blend);
  std::fill(field, field + static_cast<std::size_t>(dims.prod()), far);
  for (const Piece& s : pieces) {
    const Eigen::Vector3i a =
        ((s.lo - lo).array() / spacing - 1 - blend / spacing).floor().cast<int>().max(0);
    const Eigen::Vector3i b = ((s.hi - lo).array() / spacing + 1 + blend / spacing)
                                  .ceil()
                                  .cast<int>()
                                  .min(dims.array() - 1);
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) {
          const Vector3d p = lo + spacing * Vector3d(x, y, z);
          float& v = field[(static_cast<std::size_t>(z) * dims.y() + y) * dims.x() + x];
          v = static_cast<float>(smoothMin(v, distanceTo(s, p), blend));
        }
  }
  return image;
}

}  // namespace

core::BodyMesh buildBody(const core::Skeleton& skeleton, const BodyShape& shape,
                         BodyReport* report) {
  Builder builder(skeleton, shape);
  builder.addLimbs();
  builder.addTrunkAndHead();
  const std::vector<Piece>& pieces = builder.pieces();
  const double stature = builder.stature();
  const double blend = kBlendOfStature * stature;

  vtkNew<vtkImageData> field = sampleField(pieces, kGridOfStature * stature, blend);
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(field);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  vtkNew<vtkPolyDataConnectivityFilter> largest;
  largest->SetInputConnection(contour->GetOutputPort());
  largest->SetExtractionModeToLargestRegion();
  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(largest->GetOutputPort());
  smooth->SetNumberOfIterations(15);
  smooth->SetPassBand(0.1);
  smooth->NormalizeCoordinatesOn();
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->Update();
  const vtkIdType raw = smooth->GetOutput()->GetNumberOfCells();
  vtkNew<vtkQuadricDecimation> decimate;
  decimate->SetInputConnection(smooth->GetOutputPort());
  decimate->SetTargetReduction(std::clamp(
      1.0 - shape.targetTriangles / static_cast<double>(std::max<vtkIdType>(raw, 1)), 0.0, 0.95));
  decimate->VolumePreservationOn();
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(decimate->GetOutputPort());
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->ComputePointNormalsOn();
  normals->Update();
  vtkPolyData* surface = normals->GetOutput();

  core::BodyMesh mesh;
  const double unit = skeleton.lengthUnit().metresPerUnit;
  mesh.parents.assign(skeleton.parents().begin(), skeleton.parents().end());
  {
    const Rest& pose = builder.pose();
    mesh.bindChannels.assign(pose.channels.data(), pose.channels.data() + pose.channels.size());
    for (const Vector3d& p : pose.joint) mesh.restJoints.push_back((p / unit).cast<float>());
    for (const Eigen::Quaterniond& q : pose.turn) mesh.bindTurns.push_back(q.cast<float>());
  }
  vtkDataArray* n = surface->GetPointData()->GetNormals();
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i) {
    double p[3], d[3];
    surface->GetPoint(i, p);
    n->GetTuple(i, d);
    mesh.vertices.push_back((Vector3d(p[0], p[1], p[2]) / unit).cast<float>());
    mesh.normals.push_back(Vector3d(d[0], d[1], d[2]).normalized().cast<float>());
  }
  vtkCellArray* polys = surface->GetPolys();
  polys->InitTraversal();
  vtkIdType count;
  const vtkIdType* ids;
  while (polys->GetNextCell(count, ids))
    if (count == 3)
      mesh.triangles.push_back(
          {static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2])});

  // Weights: the segments near the vertex's nearest, falling smoothly over the blending width,
  // among the joints a few bones from the nearest segment's: legs that touch at rest (the
  // thighs at the crotch) do not share vertices, which would stretch a web between them as
  // they part.
  const double width = kWeightOfStature * stature;
  const int joints = skeleton.jointCount();
  std::vector<std::vector<int>> neighbours(joints);
  for (int j = 0; j < joints; ++j)
    if (skeleton.parent(j) >= 0) {
      neighbours[j].push_back(skeleton.parent(j));
      neighbours[skeleton.parent(j)].push_back(j);
    }
  std::vector<double> nearest(joints);
  std::vector<int> hops(joints, -1), reached;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const Vector3d p = v.cast<double>() * unit;
    std::fill(nearest.begin(), nearest.end(), std::numeric_limits<double>::infinity());
    double best = std::numeric_limits<double>::infinity();
    int closest = 0;
    for (const Piece& s : pieces) {
      const double d = distanceTo(s, p);
      nearest[s.joint] = std::min(nearest[s.joint], d);
      if (d < best) {
        best = d;
        closest = s.joint;
      }
    }
    // The joints within kWeightHops bones of the closest segment's.
    for (int j : reached) hops[j] = -1;
    reached.assign(1, closest);
    hops[closest] = 0;
    for (std::size_t i = 0; i < reached.size(); ++i)
      if (hops[reached[i]] < kWeightHops)
        for (int next : neighbours[reached[i]])
          if (hops[next] < 0) {
            hops[next] = hops[reached[i]] + 1;
            reached.push_back(next);
          }
    std::array<std::pair<double, int>, 4> top{};
    for (int j : reached) {
      const double t = (nearest[j] - best) / width;
      if (!(t < 1)) continue;
      const double w = 1 - t * t * (3 - 2 * t);
      for (int k = 0; k < 4; ++k)
        if (w > top[k].first) {
          std::move_backward(top.begin() + k, top.end() - 1, top.end());
          top[k] = {w, j};
          break;
        }
    }
    double sum = 0;
    for (const auto& [w, j] : top) sum += w;
    std::array<int, 4> joint{};
    std::array<float, 4> weight{};
    for (int k = 0; k < 4; ++k) {
      joint[k] = top[k].first > 0 ? top[k].second : 0;
      weight[k] = static_cast<float>(top[k].first / sum);
    }
    mesh.joints.push_back(joint);
    mesh.weights.push_back(weight);
  }
  if (report) {
    report->statureMetres = stature;
    report->massKg = builder.mass();
    report->triangles = mesh.triangleCount();
    const MeshCheck check = checkMesh(mesh, false);
    report->volumeLitres = check.signedVolume * unit * unit * unit * 1000;
  }
  return mesh;
}

}  // namespace trajex::body
