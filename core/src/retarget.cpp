#include "trajex/core/retarget.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "trajex/core/bvh_layout.h"
#include "trajex/core/endpoint_fit.h"
#include "trajex/core/error.h"
#include "trajex/core/joint_names.h"
#include "trajex/core/kinematics.h"

namespace trajex::core {

namespace {

// Boys' ratios to stature (../shared/ANTHROPOMETRY.md: Snyder et al. 1977, NL4, Berkeley; the
// adult row after Drillis & Contini 1966). Columns: age, head, sitting height, leg (H − sitting),
// arm (acromion–wrist), hand, foot, biacromial, trochanteric.
struct Row {
  double age, head, sitting, leg, arm, hand, foot, shoulders, hips;
};
constexpr Row kRows[] = {
    {2, .189, .604, .396, .322, .113, .157, .229, .191},
    {4, .176, .555, .445, .320, .113, .159, .228, .183},
    {6, .162, .541, .459, .329, .111, .157, .224, .174},
    {8, .150, .531, .469, .333, .109, .156, .218, .171},
    {10, .143, .520, .480, .337, .109, .157, .221, .170},
    {12, .136, .513, .487, .343, .109, .158, .216, .174},
    {18, .127, .524, .476, .343, .110, .154, .236, .196},  // adult
};
// CDC 2000 median stature of boys (m) by age.
constexpr std::array<std::pair<double, double>, 7> kStature{
    {{2, 0.865}, {4, 1.025}, {6, 1.157}, {8, 1.281}, {10, 1.388}, {12, 1.493}, {20, 1.768}}};

BodyProportions fromRow(const Row& r) {
  BodyProportions p;
  p.head = r.head;
  p.leg = r.leg;
  p.arm = r.arm;
  p.hand = r.hand;
  p.foot = r.foot;
  p.shoulders = r.shoulders;
  p.hips = r.hips;
  p.trunk = r.sitting - r.head;
  return p;
}

double statureAt(double age) {
  if (age >= kStature.back().first) return kStature.back().second;
  for (std::size_t i = 1; i < kStature.size(); ++i)
    if (age <= kStature[i].first) {
      const auto [a0, h0] = kStature[i - 1];
      const auto [a1, h1] = kStature[i];
      return h0 + (h1 - h0) * (age - a0) / (a1 - a0);
    }
  return kStature.back().second;
}

bool has(const std::string& name, std::initializer_list<std::string_view> words) {
  return nameHasAny(name, words);
}

std::vector<BodyPart> classify(const Skeleton& s) {
  const int n = s.jointCount();
  std::vector<BodyPart> part(n, BodyPart::Trunk);
  auto markSubtree = [&](int top, BodyPart p) {
    for (int j = top + 1; j < n; ++j)
      for (int a = s.parent(j); a >= 0; a = s.parent(a))
        if (a == top) {
          part[j] = p;
          break;
        }
  };
  // Bones that start at a neck or head joint; the bone up to the lowest neck joint is trunk.
  for (int j = 0; j < n; ++j) {
    const int p = s.parent(j);
    if (p >= 0 && has(s.name(p), {"neck", "head"})) part[j] = BodyPart::Head;
  }
  for (int j = 0; j < n; ++j) {
    const int p = s.parent(j);
    // The topmost foot joint of a chain: ankle A; knee K above it; hip H above that.
    if (has(s.name(j), {"foot", "ankle"}) && p >= 0 && !has(s.name(p), {"foot", "ankle"})) {
      const int k = p;
      const int h = s.parent(k);
      part[j] = BodyPart::Leg;  // shank: knee → ankle
      part[k] = BodyPart::Leg;  // thigh: hip → knee
      if (h >= 0) part[h] = BodyPart::Hips;
      markSubtree(j, BodyPart::Foot);
    }
    // The topmost hand joint: wrist W; elbow E above; shoulder S above that.
    if (has(s.name(j), {"hand", "wrist"}) && p >= 0 && !has(s.name(p), {"hand", "wrist"})) {
      const int e = p;
      const int sh = s.parent(e);
      part[j] = BodyPart::Arm;  // forearm
      part[e] = BodyPart::Arm;  // upper arm
      if (sh >= 0) part[sh] = BodyPart::Shoulders;
      markSubtree(j, BodyPart::Hand);
    }
  }
  for (int r : s.roots()) part[r] = BodyPart::Other;
  return part;
}

// The sync method's exaggeration: every step (from one foot strike to the next, at least 0.1 s)
// stretched by `factor` with the end-point fit. Odd reflection at the range ends puts the end
// points exactly on the chords, so each step covers `factor` times its ground.
FitResult stretchSteps(const Trajectories& positions, double fps, const FootContacts& contacts,
                       const std::vector<int>& joints, double factor) {
  const int frames = positions.frameCount();
  std::vector<int> strikes{0};
  for (const auto& c : contacts.contact)
    for (int f = 1; f < frames; ++f)
      if (c[f] && !c[f - 1]) strikes.push_back(f);
  strikes.push_back(frames - 1);
  std::sort(strikes.begin(), strikes.end());
  std::vector<FrameRange> ranges;
  const int minimum = std::max(2, static_cast<int>(0.1 * fps));
  for (std::size_t i = 1; i < strikes.size(); ++i) {
    const int start = ranges.empty() ? 0 : ranges.back().last;
    if (strikes[i] - start >= minimum) ranges.push_back({start, strikes[i]});
  }
  if (ranges.empty()) ranges.push_back({0, frames - 1});
  ranges.back().last = frames - 1;
  FitOptions fit;
  // Each step starts where the previous one left the body: the stretched travel accumulates.
  fit.after = AfterEdit::Carry;
  // The paper's two widths over each step alone, oddly reflected at its ends.
  fit.sigmaRange = SigmaRange{};
  fit.boundary = Boundary::Reflect;
  fit.extrapolation = 2.0;
  return stretch(positions, fps, ranges, joints, factor, fit);
}

double ratioOf(const BodyProportions& p, BodyPart part) {
  switch (part) {
    case BodyPart::Trunk:
      return p.trunk;
    case BodyPart::Head:
      return p.head;
    case BodyPart::Leg:
      return p.leg;
    case BodyPart::Foot:
      return p.foot;
    case BodyPart::Arm:
      return p.arm;
    case BodyPart::Hand:
      return p.hand;
    case BodyPart::Shoulders:
      return p.shoulders;
    case BodyPart::Hips:
      return p.hips;
    case BodyPart::Other:
      return 1;
  }
  return 1;
}

// The actor's stature in metres: the vertical extent of the body (joints and end sites, so the
// top of the head counts) on the take's frames, 90th percentile so that a jump does not inflate
// it. Uses the motion rather than the rest pose, which some files (Bandai Namco) lay along an axis.
double measuredStature(const Skeleton& s, const Motion& m) {
  const WorldMotion w = forwardKinematics(s, m, {.rotations = true});
  const Trajectories ends = endSitePositions(s, m, w);
  std::vector<double> extents(m.frameCount());
  for (int f = 0; f < m.frameCount(); ++f) {
    double lo = 1e300, hi = -1e300;
    for (int j = 0; j < s.jointCount(); ++j) {
      lo = std::min(lo, w.positions.position(j, f).y());
      hi = std::max(hi, w.positions.position(j, f).y());
    }
    for (int e = 0; e < ends.jointCount(); ++e) {
      lo = std::min(lo, ends.position(e, f).y());
      hi = std::max(hi, ends.position(e, f).y());
    }
    extents[f] = hi - lo;
  }
  if (extents.empty()) return 0;
  std::sort(extents.begin(), extents.end());
  return extents[static_cast<std::size_t>(0.9 * static_cast<double>(extents.size() - 1))] *
         s.lengthUnit().metresPerUnit;
}

}  // namespace

BodyProportions childProportions(double age) {
  if (!(age >= 2) || age > 99) throw InputError("child proportions are tabulated from age 2");
  BodyProportions p;
  if (age >= kRows[6].age) {
    p = fromRow(kRows[6]);
  } else {
    for (int i = 1; i < 7; ++i)
      if (age <= kRows[i].age) {
        const double t = (age - kRows[i - 1].age) / (kRows[i].age - kRows[i - 1].age);
        const BodyProportions a = fromRow(kRows[i - 1]);
        const BodyProportions b = fromRow(kRows[i]);
        auto mix = [t](double x, double y) { return x + t * (y - x); };
        p.head = mix(a.head, b.head);
        p.leg = mix(a.leg, b.leg);
        p.arm = mix(a.arm, b.arm);
        p.hand = mix(a.hand, b.hand);
        p.foot = mix(a.foot, b.foot);
        p.shoulders = mix(a.shoulders, b.shoulders);
        p.hips = mix(a.hips, b.hips);
        p.trunk = mix(a.trunk, b.trunk);
        break;
      }
  }
  p.ageYears = age;
  p.statureMetres = statureAt(age);
  return p;
}

BodyProportions childProportionsForStature(double h) {
  if (!(h >= kStature.front().second) || h > kStature.back().second)
    throw InputError("child stature must be between 0.865 m (age 2) and 1.768 m (adult)");
  double age = kStature.back().first;
  for (std::size_t i = 1; i < kStature.size(); ++i)
    if (h <= kStature[i].second) {
      const auto [a0, h0] = kStature[i - 1];
      const auto [a1, h1] = kStature[i];
      age = a0 + (a1 - a0) * (h - h0) / (h1 - h0);
      break;
    }
  BodyProportions p = childProportions(age);
  p.statureMetres = h;
  return p;
}

BodyProportions adultProportions(double h) {
  BodyProportions p = fromRow(kRows[6]);
  p.statureMetres = h;
  return p;
}

BodyPart bodyPartOf(const Skeleton& skeleton, int joint) {
  return classify(skeleton)[joint];
}

const char* bodyPartName(BodyPart p) {
  switch (p) {
    case BodyPart::Trunk:
      return "trunk";
    case BodyPart::Head:
      return "head";
    case BodyPart::Leg:
      return "leg";
    case BodyPart::Foot:
      return "foot";
    case BodyPart::Arm:
      return "arm";
    case BodyPart::Hand:
      return "hand";
    case BodyPart::Shoulders:
      return "shoulders";
    case BodyPart::Hips:
      return "hips";
    case BodyPart::Other:
      return "other";
  }
  return "?";
}

RetargetResult retargetToProportions(const Skeleton& skeleton, const Motion& motion,
                                     const BodyProportions& target,
                                     const RetargetOptions& options) {
  const SkeletalMotion source = toBvhLayout(skeleton, motion);
  const Skeleton& s = source.skeleton;
  const int n = s.jointCount();
  const int frames = source.motion.frameCount();
  RetargetReport report;
  report.sourceStature = options.sourceStatureMetres > 0 ? options.sourceStatureMetres
                                                         : measuredStature(s, source.motion);
  report.targetStature = target.statureMetres;
  if (!(report.sourceStature > 0.3))
    throw InputError("cannot measure the source skeleton's stature");
  const BodyProportions adult = adultProportions(report.sourceStature);
  const std::vector<BodyPart> parts = classify(s);
  auto scaleOf = [&](BodyPart p) {
    return ratioOf(target, p) / ratioOf(adult, p) * target.statureMetres / report.sourceStature;
  };
  report.legRatio = scaleOf(BodyPart::Leg);

  // The child's skeleton: every bone scaled by its body part's ratio. An end site continues the
  // bone of its joint's part, or the part below it.
  std::vector<Joint> joints(s.joints().begin(), s.joints().end());
  for (int j = 0; j < n; ++j) {
    joints[j].offset *= parts[j] == BodyPart::Other ? scaleOf(BodyPart::Trunk) : scaleOf(parts[j]);
    if (joints[j].endSite) {
      BodyPart p = parts[j];
      if (p == BodyPart::Leg) p = BodyPart::Foot;
      if (p == BodyPart::Arm) p = BodyPart::Hand;
      *joints[j].endSite *= scaleOf(p == BodyPart::Other ? BodyPart::Trunk : p);
    }
  }
  const Skeleton child(std::move(joints), s.lengthUnit(), AngleUnit::Degrees);

  // Root travel: horizontal displacement from the start scaled by k (naive) or R (velocity); the
  // height above the lowest foot point scaled by k.
  const Trajectories sourcePositions = jointPositions(s, source.motion);
  double ground = sourcePositions.data().col(1).minCoeff();
  for (int j = 0; j < n; ++j) ground = std::min(ground, sourcePositions.channel(j, 1).minCoeff());
  const double k = report.legRatio;
  report.velocityRatio = options.velocityRatio > 0 ? options.velocityRatio : std::sqrt(k);
  const double horizontal = options.method == RetargetMethod::Velocity ? report.velocityRatio : k;
  // Which joint carries the travel: the root, or — when the root stays put, as Bandai Namco's
  // ground-level joint_Root does — its child with animated translation (their Hips).
  const int root = s.roots().front();
  double rootRange = 0;
  for (int f = 0; f < frames; ++f)
    rootRange = std::max(
        rootRange,
        (source.motion.localTranslation(root, f) - source.motion.localTranslation(root, 0)).norm());
  const bool rootStays = rootRange < 1e-9 * std::max(1.0, s.restHeight());
  auto carriesTravel = [&](int j) {
    return s.parent(j) < 0 || (rootStays && s.parent(j) == root && s.hasAnimatedTranslation(j));
  };
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(n) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d start = source.motion.localTranslation(j, 0);
    const double base =
        s.parent(j) < 0 ? ground : 0.0;  // height measured from the ground or the root
    const double partScale =
        parts[j] == BodyPart::Other ? scaleOf(BodyPart::Trunk) : scaleOf(parts[j]);
    for (int f = 0; f < frames; ++f) {
      const std::size_t i = static_cast<std::size_t>(j) * frames + f;
      rotations[i] = source.motion.localRotation(j, f);
      const Eigen::Vector3d t = source.motion.localTranslation(j, f);
      if (carriesTravel(j))
        translations[i] =
            Eigen::Vector3d(start.x() + horizontal * (t.x() - start.x()), base + k * (t.y() - base),
                            start.z() + horizontal * (t.z() - start.z()));
      else
        translations[i] =
            s.hasAnimatedTranslation(j) ? Eigen::Vector3d(partScale * t) : child.joint(j).offset;
    }
  }
  RetargetResult result;
  result.skeleton = child;
  result.motion = Motion::fromPose(child, source.motion.frameTime(), rotations, translations);

  if (options.method == RetargetMethod::Sync) {
    // Exaggerate the miniature so it covers the adult's path: each step (between successive
    // foot strikes) stretched by 1/k with the end-point fit, then IK with planted feet.
    const Trajectories small = jointPositions(child, result.motion);
    const FootContacts contacts = detectFootContacts(child, small, result.motion.fps());
    const FitResult stretched =
        stretchSteps(small, result.motion.fps(), contacts, std::vector<int>{}, 1.0 / k);
    IkOptions ik;
    ik.keepFeet = true;
    ik.contacts = contacts;
    IkResult solved = solveIk(child, result.motion, stretched.positions, ik);
    result.motion = std::move(solved.motion);
    report.boneLengthError = solved.report.boneLengthError;
  }

  const Trajectories childPositions = jointPositions(child, result.motion);
  const FootContacts childContacts = detectFootContacts(child, childPositions, result.motion.fps());
  const FootContacts sourceContacts = detectFootContacts(s, sourcePositions, source.motion.fps());
  report.footSkate = footSkate(childContacts, childPositions, result.motion.fps());
  report.sourceFootSkate = footSkate(sourceContacts, sourcePositions, source.motion.fps());
  int mover = root;  // the joint whose travel is compared: the root or the joint carrying it
  for (int j = 0; j < n; ++j)
    if (j != root && carriesTravel(j)) mover = j;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d a =
        sourcePositions.position(mover, f) - sourcePositions.position(mover, 0);
    const Eigen::Vector3d c = childPositions.position(mover, f) - childPositions.position(mover, 0);
    const double gap = std::hypot(a.x() - c.x(), a.z() - c.z());
    report.progressGapMax = std::max(report.progressGapMax, gap);
    if (f == frames - 1) report.progressGapEnd = gap;
  }
  result.report = report;
  return result;
}

namespace {

// The joint that stands for a landmark, −1 when the skeleton has none.
int landmarkIndex(const Skeleton& s, const Landmark& l) {
  return landmarkJoint(s, l).value_or(-1);
}
int landmarkIndex(const Skeleton& s, const char* landmark) {
  return landmarkJoint(s, std::string_view(landmark)).value_or(-1);
}

// One frame of the rest pose: no rotation, every joint at its offset (BVH translation channels
// replace offsets, so zero channels would not do for them).
Motion restMotion(const Skeleton& s, double frameTime) {
  if (!s.isBvhCompatible())
    return Motion::fromChannels(s, frameTime, ChannelMatrix::Zero(1, s.channelCount()));
  std::vector<Eigen::Quaterniond> rotations(s.jointCount(), Eigen::Quaterniond::Identity());
  std::vector<Eigen::Vector3d> translations(s.jointCount());
  for (int j = 0; j < s.jointCount(); ++j) translations[j] = s.joint(j).offset;
  return Motion::fromPose(s, frameTime, rotations, translations);
}

}  // namespace

SkeletonRetargetResult retargetToSkeleton(
    const Skeleton& sourceSkeleton, const Motion& motion, const Skeleton& targetIn,
    const std::vector<std::pair<std::string, std::string>>& jointMap,
    const RetargetOptions& options) {
  const SkeletalMotion source = toBvhLayout(sourceSkeleton, motion);
  const SkeletalMotion target = toBvhLayout(targetIn, restMotion(targetIn, motion.frameTime()));
  const Skeleton& s = source.skeleton;
  const Skeleton& t = target.skeleton;
  SkeletonRetargetReport report;
  if (jointMap.empty()) {
    std::string missing;
    for (const Landmark& l : landmarks()) {
      const int a = landmarkIndex(s, l);
      const int b = landmarkIndex(t, l);
      if (a >= 0 && b >= 0) {
        report.pairs.emplace_back(s.name(a), t.name(b));
      } else {
        missing += (missing.empty() ? "" : ", ") + std::string(l.name) +
                   (a < 0 ? " (source)" : "") + (b < 0 ? " (target)" : "");
      }
    }
    if (!missing.empty())
      throw InputError("cannot match the skeletons; unmapped landmarks: " + missing +
                       " (give a joint map of source to target names)");
  } else {
    for (const auto& [from, to] : jointMap) {
      if (!s.find(from)) throw InputError("joint map: the source has no joint '" + from + "'");
      if (!t.find(to)) throw InputError("joint map: the target has no joint '" + to + "'");
      report.pairs.emplace_back(from, to);
    }
  }

  // Size: the ratio of the left legs (hip to knee to ankle), measured in the rest poses.
  const Trajectories sourceRest = jointPositions(s, restMotion(s, motion.frameTime()));
  const Trajectories targetRest = jointPositions(t, restMotion(t, motion.frameTime()));
  auto leg = [](const Skeleton& k, const Trajectories& p) {
    const int h = landmarkIndex(k, "left hip"), n = landmarkIndex(k, "left knee"),
              a = landmarkIndex(k, "left ankle");
    if (h < 0 || n < 0 || a < 0) return 0.0;
    return (p.position(h, 0) - p.position(n, 0)).norm() +
           (p.position(n, 0) - p.position(a, 0)).norm();
  };
  const double sourceLeg = leg(s, sourceRest);
  const double targetLeg = leg(t, targetRest);
  if (!(sourceLeg > 0) || !(targetLeg > 0))
    throw InputError("both skeletons need a left hip, knee and ankle to compare their sizes");
  report.scale = targetLeg / sourceLeg;

  // Targets: the mapped source joints, scaled about the start point on the ground.
  const Trajectories sp = jointPositions(s, source.motion);
  const int frames = source.motion.frameCount();
  double ground = 1e300;
  for (int j = 0; j < s.jointCount(); ++j) ground = std::min(ground, sp.channel(j, 1).minCoeff());
  const int sourceRoot = s.roots().front();
  const Eigen::Vector3d origin(sp.position(sourceRoot, 0).x(), ground,
                               sp.position(sourceRoot, 0).z());
  Trajectories targets(t.jointCount(), frames);
  std::vector<double> weights(t.jointCount(), 0.0);
  for (const auto& [from, to] : report.pairs) {
    const int a = *s.find(from);
    const int b = *t.find(to);
    weights[b] = 1;
    for (int f = 0; f < frames; ++f)
      targets.setPosition(b, f, origin + report.scale * (sp.position(a, f) - origin));
  }
  std::vector<int> mapped;
  for (int j = 0; j < t.jointCount(); ++j)
    if (weights[j] > 0) mapped.push_back(j);
  // The physical size ratio (the files may use different length units, as CMU and Bandai Namco
  // do); travel is compared in metres.
  const double unitRatio = s.lengthUnit().metresPerUnit / t.lengthUnit().metresPerUnit;
  const double k = report.scale / unitRatio;
  auto horizontalTravel = [&](int f) {
    Eigen::Vector3d d = sp.position(sourceRoot, f) - sp.position(sourceRoot, 0);
    d.y() = 0;
    return d;
  };
  if (options.method == RetargetMethod::Velocity) {
    // Travel moves on at the speed ratio instead of the size ratio.
    const double r = options.velocityRatio > 0 ? options.velocityRatio : std::sqrt(k);
    for (int j : mapped)
      for (int f = 0; f < frames; ++f)
        targets.setPosition(
            j, f, targets.position(j, f) + (r / k - 1) * report.scale * horizontalTravel(f));
  }
  const FootContacts contacts = detectFootContacts(t, targets, source.motion.fps());
  if (options.method == RetargetMethod::Sync && std::abs(k - 1) > 1e-9) {
    // Each step stretched by 1/k, so the target covers the source's path.
    targets = stretchSteps(targets, source.motion.fps(), contacts, mapped, 1.0 / k).positions;
  }
  // The target's own take is its rest pose, carried along by the pelvis so the IK starts close.
  const int root = t.roots().front();
  const int pelvis = landmarkIndex(t, "pelvis");
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(t.jointCount()) * frames,
                                            Eigen::Quaterniond::Identity());
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int j = 0; j < t.jointCount(); ++j)
    for (int f = 0; f < frames; ++f)
      translations[static_cast<std::size_t>(j) * frames + f] =
          j == root && pelvis == root && weights[root] > 0 ? targets.position(root, f)
                                                           : t.joint(j).offset;
  const Motion rest = Motion::fromPose(t, motion.frameTime(), rotations, translations);
  IkOptions ik;
  ik.jointWeights = weights;
  ik.maxIterations = 8;
  ik.poseWeight = 1e-4;  // the rest pose is only a regulariser here, not a pose to stay near
  if (options.method == RetargetMethod::Sync) {
    ik.keepFeet = true;
    ik.contacts = contacts;
  }
  IkResult solved = solveIk(t, rest, targets, ik);
  double sum = 0;
  int count = 0;
  for (int j = 0; j < t.jointCount(); ++j)
    if (weights[j] > 0) {
      sum += solved.report.trackingRms[j] * solved.report.trackingRms[j];
      ++count;
    }
  report.trackingRms = count ? std::sqrt(sum / count) : 0;
  report.footSkate = footSkate(detectFootContacts(t, solved.positions, source.motion.fps()),
                               solved.positions, source.motion.fps());
  report.boneLengthError = solved.report.boneLengthError;
  if (pelvis >= 0) {
    // How far behind the source the target ends, in the source's units.
    const Eigen::Vector3d a = horizontalTravel(frames - 1);
    Eigen::Vector3d c =
        solved.positions.position(pelvis, frames - 1) - solved.positions.position(pelvis, 0);
    c.y() = 0;
    report.progressGapEnd = (a - c / unitRatio).norm();
  }
  return {std::move(solved.skeleton), std::move(solved.motion), report};
}

}  // namespace trajex::core
