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

// CDC 2000 median weight of boys (kg) by age: the M of the weight-for-age chart (wtage.csv) at
// 24, 48.5, 72.5, … 144.5 and 240 months, the rows the statures above are from. With the median
// stature it gives the body mass index a body of that age is built with (12.67 kg / 0.865² m =
// 16.9 at 2, 20.78 / 1.157² = 15.5 at 6, 70.60 / 1.768² = 22.6 at 20).
constexpr std::array<std::pair<double, double>, 7> kWeight{
    {{2, 12.67}, {4, 16.32}, {6, 20.78}, {8, 25.75}, {10, 32.09}, {12, 40.67}, {20, 70.60}}};

double interpolate(const std::array<std::pair<double, double>, 7>& table, double age) {
  if (age >= table.back().first) return table.back().second;
  for (std::size_t i = 1; i < table.size(); ++i)
    if (age <= table[i].first) {
      const auto [a0, v0] = table[i - 1];
      const auto [a1, v1] = table[i];
      return v0 + (v1 - v0) * (age - a0) / (a1 - a0);
    }
  return table.back().second;
}

double statureAt(double age) {
  return interpolate(kStature, age);
}

double bodyMassIndexAt(double age) {
  const double h = statureAt(age);
  return interpolate(kWeight, age) / (h * h);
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

// Winter 2009 (after Drillis & Contini 1966): thigh + shank and ankle height as fractions of
// stature.
constexpr double kThighShank = 0.245 + 0.246;
constexpr double kAnkleHeight = 0.039;
// From the head's end site (CMU, cgspeed: the forehead) or, without one, from the head joint
// (Bandai Namco: at the neck) to the vertex, as fractions of stature.
constexpr double kHeadTopFromEndSite = 0.045;
constexpr double kHeadTopFromJoint = 0.16;

double boneLength(const Skeleton& s, int j) {
  return s.joint(j).offset.norm();
}

// A leg: hip joint, knee, ankle (the topmost foot joint), found by name as classify does.
struct LegChain {
  int hip = -1, knee = -1, ankle = -1;
};
std::vector<LegChain> legChains(const Skeleton& s) {
  std::vector<LegChain> legs;
  for (int j = 0; j < s.jointCount(); ++j) {
    const int p = s.parent(j);
    if (has(s.name(j), {"foot", "ankle"}) && p >= 0 && !has(s.name(p), {"foot", "ankle"}) &&
        s.parent(p) >= 0)
      legs.push_back({s.parent(p), p, j});
  }
  return legs;
}
double thighShank(const Skeleton& s) {
  const std::vector<LegChain> legs = legChains(s);
  double sum = 0;
  for (const LegChain& l : legs) sum += boneLength(s, l.knee) + boneLength(s, l.ankle);
  return legs.empty() ? 0.0 : sum / static_cast<double>(legs.size());
}
int headJoint(const Skeleton& s) {
  if (const auto h = landmarkJoint(s, "head")) return *h;
  for (int j = 0; j < s.jointCount(); ++j)
    if (has(s.name(j), {"head"})) return j;
  return -1;
}
double headEndSite(const Skeleton& s, int head) {
  const auto& e = s.joint(head).endSite;
  return e ? e->norm() : 0.0;
}
bool isAncestor(const Skeleton& s, int a, int j) {
  for (int p = j; p >= 0; p = s.parent(p))
    if (p == a) return true;
  return false;
}
// The joints whose bones lie on the path from the hip joint to the head joint.
std::vector<int> hipToHead(const Skeleton& s, int hip, int head) {
  std::vector<int> path;
  int common = hip;
  while (common >= 0 && !isAncestor(s, common, head)) {
    path.push_back(common);
    common = s.parent(common);
  }
  for (int j = head; j >= 0 && j != common; j = s.parent(j)) path.push_back(j);
  return path;
}

// Horizontal distance (x, z) of two points.
double horizontal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// The source's stature from the top of its head above the floor (the lowest foot point of the
// take), 90th percentile of the frames so that a crouch or a jump does not decide it.
double headTopStature(const Skeleton& s, const Motion& m, const Trajectories& positions) {
  const int head = headJoint(s);
  if (head < 0 || m.frameCount() == 0) return 0;
  const WorldMotion w = forwardKinematics(s, m, {.rotations = true});
  const double end = headEndSite(s, head);
  const double allowance = headTopAllowance(s, head);
  double floor = 1e300;
  for (int j = 0; j < s.jointCount(); ++j)
    if (isFootName(s.name(j))) floor = std::min(floor, positions.channel(j, 1).minCoeff());
  if (!(floor < 1e300)) floor = positions.data().minCoeff();
  std::vector<double> tops(m.frameCount());
  for (int f = 0; f < m.frameCount(); ++f) {
    Eigen::Vector3d top = w.positions.position(head, f);
    if (end > 0)
      top +=
          w.rotations[static_cast<std::size_t>(head) * m.frameCount() + f] * *s.joint(head).endSite;
    tops[f] = top.y() - floor;
  }
  std::sort(tops.begin(), tops.end());
  return tops[static_cast<std::size_t>(0.9 * static_cast<double>(tops.size() - 1))] /
         (1 - allowance) * s.lengthUnit().metresPerUnit;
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
  p.bodyMassIndex = bodyMassIndexAt(age);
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
  p.bodyMassIndex = bodyMassIndexAt(kStature.back().first);
  return p;
}

BodyPart bodyPartOf(const Skeleton& skeleton, int joint) {
  return classify(skeleton)[joint];
}

std::vector<BodyPart> bodyParts(const Skeleton& skeleton) {
  return classify(skeleton);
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

bool headTopFromEndSite(const Skeleton& s, int head) {
  return headEndSite(s, head) > 0;
}

double headTopAllowance(const Skeleton& s, int head) {
  return headTopFromEndSite(s, head) ? kHeadTopFromEndSite : kHeadTopFromJoint;
}

double standingStature(const Skeleton& s) {
  const std::vector<LegChain> legs = legChains(s);
  const int head = headJoint(s);
  if (legs.empty() || head < 0) return 0;
  double up = thighShank(s);
  for (int j : hipToHead(s, legs.front().hip, head)) up += boneLength(s, j);
  const double end = headEndSite(s, head);
  up += end;
  const double allowance = kAnkleHeight + headTopAllowance(s, head);
  return up / (1 - allowance) * s.lengthUnit().metresPerUnit;
}

namespace {

// Contact onsets per foot: frames where the foot becomes planted. The detector's flags are
// first cleared of chatter: gaps shorter than 0.02 s (two frames at 120 fps, none at 30 fps)
// are not lifts, and then contacts shorter than 0.1 s are not steps. A stance lasts 0.5-0.7 s
// walking and 0.1 s only at a sprinter's top speed (Weyand et al. 2000); what is shorter is a
// shuffling foot rolling across the detector's speed threshold (CMU 131_01 has a dozen such
// 3-6 frame flags), and a child's smaller foot rolls across it at other frames than the adult's.
std::vector<std::vector<int>> onsetsOf(const FootContacts& c, double fps) {
  auto framesOf = [fps](double seconds) {
    return static_cast<int>(std::ceil(seconds * fps - 1e-9));
  };
  auto clearRuns = [](std::vector<char>& flags, char value, int shortest) {
    const int frames = static_cast<int>(flags.size());
    for (int f = 0; f < frames;) {
      int e = f;
      while (e < frames && flags[e] == flags[f]) ++e;
      // Only runs inside the take: one cut by its start or end may be longer.
      if (flags[f] == value && f > 0 && e < frames && e - f < shortest)
        std::fill(flags.begin() + f, flags.begin() + e, static_cast<char>(!value));
      f = e;
    }
  };
  std::vector<std::vector<int>> out;
  for (std::vector<char> flags : c.contact) {
    clearRuns(flags, 0, framesOf(0.02));
    clearRuns(flags, 1, framesOf(0.1));
    std::vector<int> on;
    for (int f = 1; f < static_cast<int>(flags.size()); ++f)
      if (flags[f] && !flags[f - 1]) on.push_back(f);
    out.push_back(std::move(on));
  }
  return out;
}

GaitReport gaitOf(const Skeleton& s, const FootContacts& c, const Trajectories& p, double fps,
                  double floor) {
  GaitReport g;
  const double unit = s.lengthUnit().metresPerUnit;
  g.footSkate = footSkate(c, p, fps) * unit;
  double sum = 0;
  long count = 0;
  for (std::size_t i = 0; i < c.feet.size(); ++i)
    for (int f = 0; f < p.frameCount(); ++f)
      if (c.contact[i][f]) {
        double low = 1e300;
        for (int j : c.feet[i]) low = std::min(low, p.position(j, f).y());
        sum += low - floor;
        ++count;
      }
  g.stanceHeight = count ? sum / static_cast<double>(count) * unit : 0.0;
  for (const auto& on : onsetsOf(c, fps)) g.contactOnsets += static_cast<int>(on.size());
  return g;
}

// Linear resampling of a pose sequence in time: frame i of the result is the source at frame
// i / timeScale (slerp for rotations).
void resample(std::vector<Eigen::Quaterniond>& rotations,
              std::vector<Eigen::Vector3d>& translations, int joints, int frames, int outFrames,
              double timeScale) {
  std::vector<Eigen::Quaterniond> r(static_cast<std::size_t>(joints) * outFrames);
  std::vector<Eigen::Vector3d> t(r.size());
  for (int i = 0; i < outFrames; ++i) {
    const double u = std::min(static_cast<double>(frames - 1), i / timeScale);
    const int f0 = std::min(frames - 1, static_cast<int>(std::floor(u)));
    const int f1 = std::min(frames - 1, f0 + 1);
    const double w = u - f0;
    for (int j = 0; j < joints; ++j) {
      const std::size_t a = static_cast<std::size_t>(j) * frames;
      const std::size_t o = static_cast<std::size_t>(j) * outFrames + i;
      r[o] = rotations[a + f0].slerp(w, rotations[a + f1]);
      t[o] = (1 - w) * translations[a + f0] + w * translations[a + f1];
    }
  }
  rotations = std::move(r);
  translations = std::move(t);
}

}  // namespace

RetargetResult retargetToProportions(const Skeleton& skeleton, const Motion& motion,
                                     const BodyProportions& target,
                                     const RetargetOptions& options) {
  const SkeletalMotion source = toBvhLayout(skeleton, motion);
  const Skeleton& s = source.skeleton;
  const int n = s.jointCount();
  const int frames = source.motion.frameCount();
  const double unit = s.lengthUnit().metresPerUnit;
  const double fps = source.motion.fps();
  if (frames < 2) throw InputError("retargeting needs a take of at least two frames");
  RetargetReport report;
  const Trajectories sourcePositions = jointPositions(s, source.motion);
  report.sourceStature = options.sourceStatureMetres > 0
                             ? options.sourceStatureMetres
                             : headTopStature(s, source.motion, sourcePositions);
  report.sourceStandingStature = standingStature(s);
  report.targetStature = target.statureMetres;
  report.sourceLegLength = thighShank(s) * unit;
  if (!(report.sourceLegLength > 0.1) || headJoint(s) < 0)
    throw InputError(
        "cannot measure the source skeleton: it needs legs (hip, knee, ankle) and a head");

  // The child's bones. Legs: Winter's thigh + shank fraction scaled by the child's leg/H over
  // the adult's; every other part by its table ratio relative to the legs'; then the trunk so
  // that the standing stature is the table's. Each chain keeps the source's own split.
  const BodyProportions adult = adultProportions(1);
  const std::vector<BodyPart> parts = classify(s);
  report.childLegLength = kThighShank * target.leg / adult.leg * target.statureMetres;
  const double k = report.childLegLength / report.sourceLegLength;
  report.legRatio = k;
  auto partScale = [&](BodyPart p) {
    if (p == BodyPart::Other) p = BodyPart::Trunk;
    if (p == BodyPart::Leg) return k;
    return k * (ratioOf(target, p) / ratioOf(adult, p)) / (target.leg / adult.leg);
  };
  std::vector<double> scale(n);
  for (int j = 0; j < n; ++j) scale[j] = partScale(parts[j]);
  {
    // Trunk factor: standing height (in file units, without allowances) made the table's.
    const int head = headJoint(s);
    const std::vector<LegChain> legs = legChains(s);
    double fixed = k * thighShank(s), trunk = 0;
    for (int j : hipToHead(s, legs.front().hip, head))
      (parts[j] == BodyPart::Trunk || parts[j] == BodyPart::Other ? trunk : fixed) +=
          scale[j] * boneLength(s, j);
    const double end = headEndSite(s, head);
    fixed += end * partScale(BodyPart::Head);
    const double allowance = kAnkleHeight + headTopAllowance(s, head);
    const double wanted = target.statureMetres * (1 - allowance) / unit;
    if (!(trunk > 0) || !(wanted > fixed))
      throw InputError("cannot fit the child's trunk to the source skeleton");
    const double t = (wanted - fixed) / trunk;
    for (int j = 0; j < n; ++j)
      if (parts[j] == BodyPart::Trunk || parts[j] == BodyPart::Other) scale[j] *= t;
  }
  std::vector<Joint> joints(s.joints().begin(), s.joints().end());
  for (int j = 0; j < n; ++j) {
    joints[j].offset *= scale[j];
    if (joints[j].endSite) {
      // An end site continues the bone of its joint's part, or the part below it.
      BodyPart p = parts[j];
      if (p == BodyPart::Leg) p = BodyPart::Foot;
      if (p == BodyPart::Arm) p = BodyPart::Hand;
      *joints[j].endSite *= p == parts[j] ? scale[j] : partScale(p);
    }
  }
  const Skeleton child(std::move(joints), s.lengthUnit(), AngleUnit::Degrees);
  report.childStandingStature = standingStature(child);

  // The floor: the lowest foot point of the take. Heights above it scale by k.
  double floor = 1e300;
  for (int j = 0; j < n; ++j)
    if (isFootName(s.name(j))) floor = std::min(floor, sourcePositions.channel(j, 1).minCoeff());
  if (!(floor < 1e300)) floor = sourcePositions.data().minCoeff();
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
  int mover = root;  // the joint whose travel is compared: the root or the joint carrying it
  for (int j = 0; j < n; ++j)
    if (j != root && carriesTravel(j)) mover = j;

  // The miniature: rotations copied, travel and height scaled by k (naive: travel kept).
  const double travel = options.method == RetargetMethod::Naive ? 1.0 : k;
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(n) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d start = source.motion.localTranslation(j, 0);
    const double base = s.parent(j) < 0 ? floor : 0.0;  // height from the floor or the root
    for (int f = 0; f < frames; ++f) {
      const std::size_t i = static_cast<std::size_t>(j) * frames + f;
      rotations[i] = source.motion.localRotation(j, f);
      const Eigen::Vector3d t = source.motion.localTranslation(j, f);
      if (carriesTravel(j))
        translations[i] =
            Eigen::Vector3d(start.x() + travel * (t.x() - start.x()), base + k * (t.y() - base),
                            start.z() + travel * (t.z() - start.z()));
      else
        translations[i] =
            s.hasAnimatedTranslation(j) ? Eigen::Vector3d(scale[j] * t) : child.joint(j).offset;
    }
  }
  report.velocityRatio = options.method == RetargetMethod::Naive ? 1.0 : k;
  int childFrames = frames;
  if (options.method == RetargetMethod::Velocity) {
    // Dynamic similarity: lengths × k, time × k / R (√k by default: equal Froude numbers).
    report.velocityRatio = options.velocityRatio > 0 ? options.velocityRatio : std::sqrt(k);
    report.timeScale = k / report.velocityRatio;
    childFrames =
        std::max(2, static_cast<int>(std::floor((frames - 1) * report.timeScale + 1e-9)) + 1);
    resample(rotations, translations, n, frames, childFrames, report.timeScale);
  }
  if (options.method == RetargetMethod::Sync) report.velocityRatio = 1;
  RetargetResult result;
  result.skeleton = child;
  // Unresampled, the rotations are the source's own: only the translations are new.
  result.motion = childFrames == frames
                      ? source.motion.withTranslations(child, translations)
                      : Motion::fromPose(child, source.motion.frameTime(), rotations, translations);

  const FootContacts sourceContacts = detectFootContacts(s, sourcePositions, fps);
  if (options.method == RetargetMethod::Sync) {
    const Trajectories mini = jointPositions(child, result.motion);
    // The body follows the adult's travel: shift d(f), horizontal.
    std::vector<Eigen::Vector3d> shift(frames);
    for (int f = 0; f < frames; ++f) {
      shift[f] = sourcePositions.position(mover, f) - mini.position(mover, f);
      shift[f].y() = 0;
    }
    // Each foot steps where the adult's steps: its ankle follows the adult's ankle over the
    // floor (so it is planted exactly when the adult's is, and its swing covers the adult's
    // stride, 1/k of its own: the exaggeration), at the miniature's height; the rest of the foot
    // keeps the miniature's pose about the ankle.
    const std::vector<LegChain> legs = legChains(child);
    std::vector<int> footOf(n, -1);  // leg whose ankle subtree holds the joint
    for (std::size_t i = 0; i < legs.size(); ++i)
      for (int j = 0; j < n; ++j)
        if (isAncestor(child, legs[i].ankle, j)) footOf[j] = static_cast<int>(i);
    std::vector<std::vector<Eigen::Vector3d>> footShift;  // per leg: target − miniature
    for (const LegChain& leg : legs) {
      // Heights: the miniature's near the floor (a child's foot joints sit k times lower), rising
      // to the adult's at the contact detector's 5 cm (the child lifts its feet as high), so
      // the foot leaves and reaches the floor when the adult's does:
      // g(h) = h (k + (1 − k) s(2h/h₀ − 1)) with s the smootherstep (0 below h₀/2, rising to 1
      // at h₀, flat at both ends), h above h₀: monotone, exactly the miniature's k h for a planted
      // foot (below 2.5 cm), g(h₀) = h₀ and g'(h₀) = 1.
      const double h0 = 0.05 / unit;
      std::vector<int> foot;
      for (int j = 0; j < n; ++j)
        if (isAncestor(s, leg.ankle, j) && isFootName(s.name(j))) foot.push_back(j);
      int toe = -1;
      for (int j : s.children(leg.ankle))
        if (isFootName(s.name(j)) && toe < 0) toe = j;
      const double footScale =
          toe >= 0 && boneLength(s, toe) > 0 ? boneLength(child, toe) / boneLength(s, toe) : 1.0;
      std::vector<Eigen::Vector3d> d(frames);
      for (int f = 0; f < frames; ++f) {
        d[f] = sourcePositions.position(leg.ankle, f) - mini.position(leg.ankle, f);
        if (toe >= 0) {
          // Toe on the adult's toe, ankle on the line to the adult's ankle (the child's foot is
          // the adult's in the same world orientation, scaled about the toe).
          const Eigen::Vector3d at = sourcePositions.position(toe, f);
          const Eigen::Vector3d aa = sourcePositions.position(leg.ankle, f);
          d[f] = at - footScale * (at - aa) - mini.position(leg.ankle, f);
        }
        double adultLow = 1e300, miniLow = 1e300;
        for (int j : foot) {
          adultLow = std::min(adultLow, sourcePositions.position(j, f).y() - floor);
          miniLow = std::min(miniLow, mini.position(j, f).y() - floor);
        }
        const double h = std::max(0.0, adultLow);
        const double u = std::min(1.0, h / h0);
        const double v = std::clamp(2 * u - 1, 0.0, 1.0);
        const double rise = v * v * v * (10 - 15 * v + 6 * v * v);  // smootherstep
        const double g = h * (k + (1 - k) * rise);
        d[f].y() = foot.empty() ? 0.0 : g - miniLow;
      }
      footShift.push_back(std::move(d));
    }
    // Lower the body where a leg cannot reach its foot (98 % of its length), smoothly.
    std::vector<double> drop(frames, 0.0);
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const double length = boneLength(child, legs[i].knee) + boneLength(child, legs[i].ankle);
      const double reach = 0.98 * length;
      for (int f = 0; f < frames; ++f) {
        const Eigen::Vector3d hip = mini.position(legs[i].hip, f) + shift[f];
        const Eigen::Vector3d ankle = mini.position(legs[i].ankle, f) + footShift[i][f];
        const double h = horizontal(hip, ankle);
        const double v = hip.y() - ankle.y();
        const double need = h < reach ? v - std::sqrt(reach * reach - h * h) : v;
        drop[f] = std::max(drop[f], need);
      }
    }
    {
      const int w = std::max(1, static_cast<int>(std::lround(0.08 * fps)));
      std::vector<double> wide(frames, 0.0), smooth(frames, 0.0);
      for (int f = 0; f < frames; ++f)
        for (int g = std::max(0, f - w); g <= std::min(frames - 1, f + w); ++g)
          wide[f] = std::max(wide[f], drop[g]);
      for (int f = 0; f < frames; ++f) {
        double sum = 0;
        int count = 0;
        for (int g = std::max(0, f - w); g <= std::min(frames - 1, f + w); ++g, ++count)
          sum += wide[g];
        smooth[f] = sum / count;
      }
      drop = std::move(smooth);
    }
    // Targets and a start pose: the body shifted and lowered, the feet on their footprints.
    Trajectories targets(n, frames);
    std::vector<double> weights(static_cast<std::size_t>(n) * frames, 1.0);
    std::vector<char> isKnee(n, 0);
    for (const LegChain& l : legs) isKnee[l.knee] = 1;
    for (int f = 0; f < frames; ++f)
      for (int j = 0; j < n; ++j) {
        const std::size_t w = static_cast<std::size_t>(f) * n + j;
        if (footOf[j] >= 0) {
          targets.setPosition(j, f, mini.position(j, f) + footShift[footOf[j]][f]);
          weights[w] = 30;
        } else {
          targets.setPosition(j, f,
                              mini.position(j, f) + shift[f] - Eigen::Vector3d(0, drop[f], 0));
          // Knees follow the legs; a root that stays put under the joint carrying the travel
          // (Bandai Namco's joint_Root) is not a target.
          if (isKnee[j] || (j != mover && isAncestor(child, j, mover))) weights[w] = 0;
        }
      }
    for (int f = 0; f < frames; ++f) {
      const std::size_t i = static_cast<std::size_t>(mover) * frames + f;
      translations[i] += shift[f] - Eigen::Vector3d(0, drop[f], 0);
    }
    const Motion start = source.motion.withTranslations(child, translations);
    IkOptions ik;
    ik.frameWeights = std::move(weights);
    ik.maxIterations = 10;
    ik.solveOnly = options.solveOnly;
    IkResult solved = solveIk(child, start, targets, ik);
    result.motion = std::move(solved.motion);
    report.boneLengthError = solved.report.boneLengthError;
  }

  // How the child walks against the adult.
  const Trajectories childPositions = jointPositions(child, result.motion);
  const FootContacts childContacts = detectFootContacts(child, childPositions, fps);
  report.child = gaitOf(child, childContacts, childPositions, fps, floor);
  report.source = gaitOf(s, sourceContacts, sourcePositions, fps, floor);
  report.stanceHover = report.child.stanceHeight - k * report.source.stanceHeight;
  {
    const auto a = onsetsOf(sourceContacts, fps);
    const auto c = onsetsOf(childContacts, fps);
    double sum = 0;
    int matched = 0;
    for (std::size_t i = 0; i < a.size() && i < c.size(); ++i) {
      // Pair each adult onset with the nearest child onset (mapped back to the adult's time).
      std::vector<char> used(c[i].size(), 0);
      for (int fa : a[i]) {
        int best = -1;
        double bestOffset = 1e300;
        for (std::size_t m = 0; m < c[i].size(); ++m) {
          const double o = std::abs(c[i][m] / report.timeScale - fa);
          if (!used[m] && o < bestOffset) bestOffset = o, best = static_cast<int>(m);
        }
        // A pair further apart than half a stride is no pair.
        if (best < 0 || bestOffset > 0.5 * fps) continue;
        used[best] = 1;
        ++matched;
        sum += bestOffset;
        report.onsetOffsetMaxFrames = std::max(report.onsetOffsetMaxFrames, bestOffset);
      }
    }
    report.onsetsUnmatched = report.source.contactOnsets + report.child.contactOnsets - 2 * matched;
    report.onsetOffsetMeanFrames = matched ? sum / matched : 0.0;
  }
  const int common = std::min(frames, result.motion.frameCount());
  const int tenSeconds = static_cast<int>(std::lround(10 * fps));
  for (int f = 0; f < common; ++f) {
    const Eigen::Vector3d a =
        sourcePositions.position(mover, f) - sourcePositions.position(mover, 0);
    const Eigen::Vector3d c = childPositions.position(mover, f) - childPositions.position(mover, 0);
    const double gap = std::hypot(a.x() - c.x(), a.z() - c.z()) * unit;
    report.progressGapMax = std::max(report.progressGapMax, gap);
    if (f == common - 1) report.progressGapEnd = gap;
    if (f == tenSeconds) report.progressGap10s = gap;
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
