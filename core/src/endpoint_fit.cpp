#include "trajex/core/endpoint_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>

#include "trajex/core/convolution.h"
#include "trajex/core/easing.h"
#include "trajex/core/error.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::core {

const char* fitMethodName(FitMethod m) {
  switch (m) {
    case FitMethod::Interpolate:
      return "interpolate";
    case FitMethod::Extrapolate:
      return "extrapolate";
    case FitMethod::Fallback:
      return "fallback";
    case FitMethod::Unchanged:
      return "unchanged";
  }
  return "?";
}

namespace {

void checkRange(const Trajectories& positions, const FrameRange& range) {
  if (range.first < 0 || range.last >= positions.frameCount() || range.last <= range.first)
    throw InputError("frame range " + std::to_string(range.first) + ":" +
                     std::to_string(range.last) +
                     " must hold at least two frames of the take's 0.." +
                     std::to_string(positions.frameCount() - 1));
}

// The blend weight w whose end displacement d1 + w·(d2 − d1) has the target's length, and how it
// was found (see the header).
struct Blend {
  double w = 0;
  FitMethod method = FitMethod::Interpolate;
};

Blend chooseWeight(const Eigen::Vector3d& d1, const Eigen::Vector3d& d2, double targetLength,
                   double limit) {
  const Eigen::Vector3d e = d2 - d1;
  const double lo = -limit;
  const double hi = 1 + limit;
  const double a = e.squaredNorm();
  const double b = 2 * d1.dot(e);
  const double c = d1.squaredNorm() - targetLength * targetLength;
  std::vector<double> roots;
  if (a > 1e-300) {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      roots.push_back(q / a);
      if (q != 0) roots.push_back(c / q);
    }
  }
  // Prefer a root inside [0, 1], then the one nearest to it.
  auto distance = [](double w) { return w < 0 ? -w : (w > 1 ? w - 1 : 0.0); };
  std::sort(roots.begin(), roots.end(),
            [&](double x, double y) { return distance(x) < distance(y); });
  if (!roots.empty() && roots.front() >= lo && roots.front() <= hi) {
    const double w = roots.front();
    return {w, distance(w) == 0 ? FitMethod::Interpolate : FitMethod::Extrapolate};
  }
  // No blend has the right length within bounds: the closest one, clamped, then scaled.
  double w = a > 1e-300 ? -d1.dot(e) / a : 0.5;
  if (!roots.empty()) w = roots.front();
  return {std::clamp(w, lo, hi), FitMethod::Fallback};
}

std::string jointLabel(const FitOptions& options, int joint) {
  if (joint >= 0 && joint < static_cast<int>(options.jointNames.size()))
    return "joint '" + options.jointNames[joint] + "'";
  return "joint " + std::to_string(joint);
}

// Frames of the edit's ease-in (from a) and of its return (after b), and what follows.
struct EditWindow {
  int easeIn = 0;
  int blend = 0;
  AfterEdit after = AfterEdit::Return;
};

EditWindow editWindow(const FitOptions& options, double fps, const FrameRange& range, int frames) {
  if (!(options.easeInS >= 0 && options.blendS >= 0 && std::isfinite(options.easeInS) &&
        std::isfinite(options.blendS)))
    throw InputError("the ease-in and blend times must be finite and not negative");
  EditWindow w;
  w.after = options.after;
  // The ease-in takes at most half the range, so the curve's own shape carries the rest.
  w.easeIn = static_cast<int>(std::min(std::round(options.easeInS * fps), range.count() / 2.0));
  w.blend = static_cast<int>(
      std::min(std::round(options.blendS * fps), static_cast<double>(frames - 1 - range.last)));
  return w;
}

// Writes input + offset over the range (offset n × 3, zero at a), eased in over its first
// frames; then, after b, either the return (a cubic Hermite from the offset and its velocity at
// b to zero with zero velocity at the blend's end: C¹ on both sides) or the carried end offset.
void applyOffset(Trajectories& out, const Trajectories& input, int joint, const FrameRange& range,
                 const EditWindow& window, Eigen::MatrixXd offset) {
  const int a = range.first;
  const int n = range.count();
  for (int i = 0; i < window.easeIn; ++i)
    offset.row(i) *= smoothstep(static_cast<double>(i) / window.easeIn);
  out.joint(joint).middleRows(a, n) = input.joint(joint).middleRows(a, n) + offset;
  const Eigen::RowVector3d end = offset.row(n - 1);
  const int after = input.frameCount() - range.last - 1;
  if (after <= 0) return;
  if (window.after == AfterEdit::Carry) {
    out.joint(joint).bottomRows(after) = input.joint(joint).bottomRows(after).rowwise() + end;
    return;
  }
  // The offset's velocity at b, per frame, from the range's last two frames.
  const Eigen::RowVector3d slope = end - offset.row(n - 2);
  const int m = window.blend;
  for (int i = 1; i <= after; ++i) {
    const int f = range.last + i;
    Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
    if (i < m) {
      const double u = static_cast<double>(i) / m;
      const double h00 = (1 + 2 * u) * (1 - u) * (1 - u);  // the value at b
      const double h10 = u * (1 - u) * (1 - u);            // the slope at b (per unit of u)
      d = h00 * end + h10 * m * slope;
    }
    out.joint(joint).row(f) = input.joint(joint).row(f) + d;
  }
}

// One joint's seed filter over the range, translated to start at j(a), into an n × 3 buffer.
// With `context`, the frames around the range within the kernel's reach are filtered with it
// (the boundary rule applies at the take's ends only); without, the range is filtered alone.
void seedOverRange(const Trajectories& positions, int joint, const Kernel& k,
                   const FrameRange& range, Boundary boundary, bool context, Eigen::MatrixXd& f) {
  const int n = range.count();
  const int lo = context ? std::max(0, range.first - k.radius) : range.first;
  const int hi = context ? std::min(positions.frameCount() - 1, range.last + k.radius) : range.last;
  const int span = hi - lo + 1;
  Eigen::VectorXd buffer(span);
  for (int c = 0; c < 3; ++c) {
    convolve(std::span<const double>(positions.channel(joint, c).data() + lo,
                                     static_cast<std::size_t>(span)),
             k, boundary, std::span<double>(buffer.data(), static_cast<std::size_t>(span)));
    f.col(c) = buffer.segment(range.first - lo, n);
  }
  const Eigen::RowVector3d shift = positions.joint(joint).row(range.first) - f.row(0);
  f.rowwise() += shift;
}

// The seed width whose gain on a smooth path is `gain`: √(2π)/σ, σ in frames (see the header).
double sigmaForGain(double gain) {
  return std::sqrt(2 * std::numbers::pi) / gain;
}

// Three significant digits, so the widths reported are the widths used.
double threeDigits(double v) {
  const double step = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return std::round(v / step) * step;
}

}  // namespace

FitResult fitEndPoints(const Trajectories& positions, double fps, const FrameRange& range,
                       std::span<const EndPointTarget> targets, const FitOptions& options) {
  checkRange(positions, range);
  if (targets.empty()) throw InputError("give at least one end-point target");
  std::set<int> seen;
  for (const EndPointTarget& t : targets) {
    if (t.joint < 0 || t.joint >= positions.jointCount())
      throw std::logic_error("target joint out of range");
    if (!seen.insert(t.joint).second) throw InputError("a joint has two targets");
    if (!t.point.allFinite()) throw InputError("target point is not finite");
  }
  const int a = range.first;
  const int n = range.count();
  const int frames = positions.frameCount();
  std::optional<Kernel> given1, given2;
  if (options.sigmaRange) {
    checkFilterWidth(options.sigmaRange->first, fps, frames);
    checkFilterWidth(options.sigmaRange->second, fps, frames);
    given1 = seedKernel(options.sigmaRange->first, fps);
    given2 = seedKernel(options.sigmaRange->second, fps);
  }

  FitResult result;
  result.positions = positions;
  SegmentFit segment;
  segment.range = range;
  Trajectories& out = result.positions;
  const EditWindow window = editWindow(options, fps, range, frames);
  // f = start + scale·R·(blend − start) over the range, applied as an offset from the input
  // that eases in over the range's start and out after it (see FitOptions).
  auto write = [&](int joint, const Eigen::MatrixXd& blend, const Eigen::Quaterniond& rotation,
                   double scale) {
    const Eigen::RowVector3d start = positions.joint(joint).row(a);
    const Eigen::Matrix3d r = rotation.toRotationMatrix() * scale;
    Eigen::MatrixXd offset(n, 3);
    for (int c = 0; c < 3; ++c)
      offset.col(c) = (start[c] + r(c, 0) * (blend.col(0).array() - start[0]) +
                       r(c, 1) * (blend.col(1).array() - start[1]) +
                       r(c, 2) * (blend.col(2).array() - start[2]))
                          .matrix() -
                      positions.joint(joint).middleRows(a, n).col(c);
    applyOffset(out, positions, joint, range, window, std::move(offset));
  };
  Eigen::MatrixXd s1(n, 3), s2(n, 3), blended(n, 3);

  const double chordScale = 1e-12 * std::max(1.0, positions.data().cwiseAbs().maxCoeff());
  // Widths the bracketing may use: the smallest valid one up to the take's length.
  const double narrowest = kMinSigmaFrames;
  const double widest = std::max(narrowest, static_cast<double>(frames));
  for (const EndPointTarget& t : targets) {
    JointFit fit;
    fit.joint = t.joint;
    fit.target = t.point;
    const Eigen::Vector3d start = positions.position(t.joint, a);
    const Eigen::Vector3d end = positions.position(t.joint, range.last);
    const Eigen::Vector3d goal = t.point - start;
    const double chord = (end - start).norm();
    if (goal.norm() <= chordScale)
      throw InputError("the target of " + jointLabel(options, t.joint) +
                       " is its start point; there is no path to exaggerate towards it");
    fit.goalGain = chord > chordScale ? goal.norm() / chord : 0;
    Eigen::Vector3d d1, d2;
    if (options.sigmaRange) {
      fit.sigma1 = options.sigmaRange->first;
      fit.sigma2 = options.sigmaRange->second;
      seedOverRange(positions, t.joint, *given1, range, options.boundary, false, s1);
      seedOverRange(positions, t.joint, *given2, range, options.boundary, false, s2);
    } else {
      if ((t.point - end).norm() <= chordScale) {  // its own end point: nothing to change
        fit.method = FitMethod::Unchanged;
        fit.fromInput = true;
        fit.gain1 = fit.gain2 = 1;
        segment.joints.push_back(fit);
        continue;
      }
      if (chord <= chordScale)
        throw InputError(jointLabel(options, t.joint) +
                         " does not move over the range; its end cannot be placed by rotation");
      // The input is the first curve; the second is the seed at a width whose gain lies beyond
      // the target's, found from the gain's 1/σ law and then checked on the joint itself.
      fit.fromInput = true;
      s1 = positions.joint(t.joint).middleRows(a, n);
      const bool longer = fit.goalGain > 1;
      double sigma =
          std::clamp(threeDigits(sigmaForGain(longer ? 2 * fit.goalGain : fit.goalGain / 2)),
                     narrowest, widest);
      for (int attempt = 0;; ++attempt) {
        fit.sigma2 = Sigma{sigma, SigmaUnit::Frames};
        seedOverRange(positions, t.joint, seedKernel(fit.sigma2, fps), range, options.boundary,
                      true, s2);
        const double gain = (s2.row(n - 1).transpose() - start).norm() / chord;
        const double next =
            std::clamp(threeDigits(sigma * (longer ? 0.7 : 1.4)), narrowest, widest);
        if ((longer ? gain >= fit.goalGain : gain <= fit.goalGain) || next == sigma ||
            attempt == 12)
          break;
        sigma = next;
      }
    }
    d1 = s1.row(n - 1).transpose() - start;
    d2 = s2.row(n - 1).transpose() - start;
    fit.gain1 = chord > chordScale ? d1.norm() / chord : 0;
    fit.gain2 = chord > chordScale ? d2.norm() / chord : 0;
    const Blend blend =
        chooseWeight(d1, d2, goal.norm(), options.sigmaRange ? options.extrapolation : 0.0);
    const Eigen::Vector3d d = (1 - blend.w) * d1 + blend.w * d2;
    if (d.norm() <= chordScale)
      throw InputError(jointLabel(options, t.joint) +
                       " does not move over the range; its end cannot be placed by rotation");
    fit.method = blend.method;
    fit.weight = blend.w;
    fit.scale = blend.method == FitMethod::Fallback ? goal.norm() / d.norm() : 1.0;
    const Eigen::Quaterniond rotation = Eigen::Quaterniond::FromTwoVectors(d, goal);
    const Eigen::AngleAxisd aa(rotation);
    fit.rotationDeg = radToDeg(aa.angle());
    fit.rotationAxis = aa.axis();
    blended = (1 - blend.w) * s1 + blend.w * s2;
    write(t.joint, blended, rotation, fit.scale);
    fit.endError = (out.position(t.joint, range.last) - t.point).norm();
    segment.joints.push_back(fit);
  }
  result.segments.push_back(std::move(segment));
  return result;
}

FrameRange shiftedFrames(const FitOptions& options, double fps, const FrameRange& range,
                         int frames) {
  const EditWindow window = editWindow(options, fps, range, frames);
  return {range.first,
          window.after == AfterEdit::Carry ? frames - 1 : range.last + window.blend - 1};
}

void shiftEndPoint(Trajectories& positions, double fps, int joint, const FrameRange& range,
                   const Eigen::Vector3d& shift, const FitOptions& options) {
  checkRange(positions, range);
  const EditWindow window = editWindow(options, fps, range, positions.frameCount());
  const int frames = positions.frameCount();
  const double span = range.last - range.first;
  for (int f = range.first; f < frames; ++f) {
    double amount = 0;
    if (f <= range.last)
      amount = smoothstep((f - range.first) / span);
    else if (window.after == AfterEdit::Carry)
      amount = 1;
    else if (f - range.last < window.blend)
      amount = 1 - smoothstep(static_cast<double>(f - range.last) / window.blend);
    else
      break;
    positions.setPosition(joint, f, positions.position(joint, f) + amount * shift);
  }
}

FitResult stretch(const Trajectories& positions, double fps, std::span<const FrameRange> ranges,
                  std::span<const int> joints, double factor, const FitOptions& options) {
  if (ranges.empty()) throw InputError("give at least one frame range");
  if (!std::isfinite(factor)) throw InputError("the stretch factor must be finite");
  std::vector<FrameRange> sorted(ranges.begin(), ranges.end());
  std::sort(sorted.begin(), sorted.end(),
            [](const FrameRange& x, const FrameRange& y) { return x.first < y.first; });
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first < sorted[i - 1].last) throw InputError("frame ranges overlap");
  std::vector<int> chosen(joints.begin(), joints.end());
  if (chosen.empty())
    for (int j = 0; j < positions.jointCount(); ++j) chosen.push_back(j);

  FitResult result;
  result.positions = positions;
  for (const FrameRange& range : sorted) {
    checkRange(result.positions, range);
    std::vector<EndPointTarget> targets;
    const double scale = 1e-9 * std::max(1.0, result.positions.data().cwiseAbs().maxCoeff());
    for (int j : chosen) {
      const Eigen::Vector3d start = result.positions.position(j, range.first);
      const Eigen::Vector3d chord = result.positions.position(j, range.last) - start;
      if (chord.norm() <= scale)
        continue;  // a joint that ends where it starts has no chord to stretch
      targets.push_back({j, start + factor * chord});
    }
    if (targets.empty())
      throw InputError("no chosen joint moves between frames " + std::to_string(range.first) +
                       " and " + std::to_string(range.last));
    FitResult step = fitEndPoints(result.positions, fps, range, targets, options);
    result.positions = std::move(step.positions);
    result.segments.push_back(std::move(step.segments.front()));
  }
  return result;
}

EndPointLine measureEndPointLine(const Trajectories& positions, double fps, int joint,
                                 const FrameRange& range, const Sigma& sigma1, const Sigma& sigma2,
                                 int steps, Boundary boundary) {
  checkRange(positions, range);
  if (steps < 2) throw std::logic_error("at least two widths are needed");
  Trajectories one(1, positions.frameCount());
  one.joint(0) = positions.joint(joint);
  const Eigen::Vector3d start = one.position(0, range.first);
  const Eigen::Vector3d chord = one.position(0, range.last) - start;
  EndPointLine line;
  line.chord = chord.norm();
  const double s2 =
      sigma2.unit == sigma1.unit
          ? sigma2.value
          : (sigma1.unit == SigmaUnit::Frames ? sigma2.frames(fps) : sigma2.seconds(fps));
  for (int i = 0; i < steps; ++i) {
    const Sigma s{sigma1.value + (s2 - sigma1.value) * i / (steps - 1), sigma1.unit};
    const Trajectories f = seedFilter(one, s, fps, boundary, range.first, range.count());
    line.sigmas.push_back(s.value);
    line.endPoints.push_back(f.position(0, range.count() - 1));
    line.gains.push_back(
        line.chord > 0 ? (line.endPoints.back() - start).dot(chord) / chord.squaredNorm() : 0);
  }
  // Best-fitting line: through the centroid along the principal direction.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : line.endPoints) centroid += p;
  centroid /= steps;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : line.endPoints) scatter += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d direction = eig.eigenvectors().col(2);
  double worst = 0;
  for (const auto& p : line.endPoints) {
    const Eigen::Vector3d v = p - centroid;
    worst = std::max(worst, (v - v.dot(direction) * direction).norm());
  }
  line.maxDistanceOverChord = line.chord > 0 ? worst / line.chord : 0;
  return line;
}

}  // namespace trajex::core
