#include "trajex/segmentation/barbic.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trajex/core/error.h"
#include "trajex/segmentation/segment_take.h"

namespace trajex::segmentation {

Eigen::MatrixXd jointQuaternions(const core::Skeleton& skeleton, const core::Motion& motion) {
  const int frames = motion.frameCount();
  std::vector<int> joints;
  for (int j = 0; j < skeleton.jointCount(); ++j)
    if (skeleton.parent(j) >= 0 && skeleton.rotationChannelCount(j) > 0) joints.push_back(j);
  Eigen::MatrixXd all(frames, 4 * static_cast<Eigen::Index>(joints.size()));
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const auto q = motion.localRotations(joints[k]);
    Eigen::Vector4d previous(1, 0, 0, 0);
    for (int f = 0; f < frames; ++f) {
      Eigen::Vector4d v(q[f].w(), q[f].x(), q[f].y(), q[f].z());
      if (v.dot(previous) < 0) v = -v;  // the same rotation, nearer the previous frame
      all.block<1, 4>(f, 4 * static_cast<Eigen::Index>(k)) = v.transpose();
      previous = v;
    }
  }
  return all;
}

Eigen::MatrixXd rotationFeatures(const core::Skeleton& skeleton, const core::Motion& motion) {
  const Eigen::MatrixXd all = jointQuaternions(skeleton, motion);
  // Components that never change (a joint that never turns, or one turning about a single axis)
  // carry no information and would make covariances singular.
  std::vector<Eigen::Index> moving;
  for (Eigen::Index c = 0; c < all.cols(); ++c)
    if (all.col(c).maxCoeff() - all.col(c).minCoeff() > 1e-9) moving.push_back(c);
  Eigen::MatrixXd out(all.rows(), static_cast<Eigen::Index>(moving.size()));
  for (std::size_t c = 0; c < moving.size(); ++c) out.col(c) = all.col(moving[c]);
  return out;
}

namespace {

int framesFor(double seconds, double fps) {
  return std::max(1, static_cast<int>(std::lround(seconds * fps)));
}

// Running sums of a growing block of frames, for its mean and scatter matrix.
class Moments {
 public:
  explicit Moments(Eigen::Index dims)
      : sum_(Eigen::VectorXd::Zero(dims)), outer_(Eigen::MatrixXd::Zero(dims, dims)) {}
  void add(const Eigen::VectorXd& x) {
    sum_ += x;
    outer_.selfadjointView<Eigen::Lower>().rankUpdate(x);
    ++count_;
  }
  int count() const { return count_; }
  Eigen::VectorXd mean() const { return sum_ / count_; }
  // Σ (x − mean)(x − mean)ᵀ
  Eigen::MatrixXd scatter() const {
    Eigen::MatrixXd s = outer_.selfadjointView<Eigen::Lower>();
    s.noalias() -= sum_ * sum_.transpose() / count_;
    return s;
  }

 private:
  Eigen::VectorXd sum_;
  Eigen::MatrixXd outer_;  // lower triangle of Σ x xᵀ
  int count_ = 0;
};

// The number of leading eigenvalues (sorted descending) that keep `energy` of their sum.
int dimensionFor(const Eigen::VectorXd& descending, double energy) {
  const double total = descending.sum();
  if (!(total > 0)) return 1;
  double kept = 0;
  for (Eigen::Index r = 0; r < descending.size(); ++r) {
    kept += descending[r];
    if (kept >= energy * total) return static_cast<int>(r + 1);
  }
  return static_cast<int>(descending.size());
}

Eigen::VectorXd descendingEigenvalues(const Eigen::MatrixXd& symmetric) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric, Eigen::EigenvaluesOnly);
  return solver.eigenvalues().reverse().cwiseMax(0.0);
}

void requireFeatures(const Eigen::MatrixXd& features) {
  if (features.cols() == 0) throw core::InputError("the take has no rotating joints to segment on");
}

// Holds each evaluated value until the next evaluation, for a per-frame curve.
void hold(std::vector<double>& curve, int from, int to, double value) {
  for (int f = std::max(from, 0); f < std::min(to, static_cast<int>(curve.size())); ++f)
    curve[f] = value;
}

}  // namespace

BaselineResult segmentPca(const Eigen::MatrixXd& features, double fps, const PcaOptions& options) {
  requireFeatures(features);
  const int n = static_cast<int>(features.rows());
  const int k = framesFor(options.initialS, fps);
  const int stride = framesFor(options.strideS, fps);
  const int lagSteps = std::max(1, framesFor(options.lagS, fps) / stride);
  BaselineResult result;
  result.cue = {"pca", std::vector<double>(n, 0.0)};
  int start = 0;
  while (start + k + (lagSteps + 1) * stride <= n) {
    Moments moments(features.cols());
    for (int f = start; f < start + k; ++f) moments.add(features.row(f).transpose());
    const int r = dimensionFor(descendingEigenvalues(moments.scatter()), options.energy);
    std::vector<double> errors, derivatives;
    int cut = -1;
    int next = start + k;  // the first frame not yet in the moments
    for (int last = start + k - 1; last < n; last += stride) {
      for (; next <= last; ++next) moments.add(features.row(next).transpose());
      const Eigen::VectorXd lambda = descendingEigenvalues(moments.scatter());
      errors.push_back(lambda.tail(lambda.size() - r).sum());  // projection error of [start, last]
      if (errors.size() <= static_cast<std::size_t>(lagSteps)) continue;
      const double d = errors.back() - errors[errors.size() - 1 - lagSteps];
      if (derivatives.size() >= static_cast<std::size_t>(lagSteps)) {
        double mean = 0, var = 0;
        for (double x : derivatives) mean += x;
        mean /= static_cast<double>(derivatives.size());
        for (double x : derivatives) var += (x - mean) * (x - mean);
        const double sd = std::sqrt(var / static_cast<double>(derivatives.size()));
        const double limit = mean + options.kSigma * sd;
        hold(result.cue.values, last, last + stride, limit > 0 ? d / limit : 0);
        if (d > limit) {
          cut = last;
          break;
        }
      }
      derivatives.push_back(d);
    }
    if (cut < 0) break;
    result.cuts.push_back(cut);
    start = cut + 1;
  }
  return result;
}

BaselineResult segmentPpca(const Eigen::MatrixXd& features, double fps,
                           const PpcaOptions& options) {
  requireFeatures(features);
  const int n = static_cast<int>(features.rows());
  const int k0 = framesFor(options.initialS, fps);
  const int t = framesFor(options.windowS, fps);
  const int step = framesFor(options.stepS, fps);
  BaselineResult result;
  result.cue = {"ppca", std::vector<double>(n, 0.0)};
  int start = 0;
  while (start + k0 + t <= n) {
    Moments moments(features.cols());
    int next = start;
    std::vector<double> h;  // H at K = k0, k0 + step, ...
    double valley = 0;
    int cut = -1;
    for (int kk = k0; start + kk + t <= n; kk += step) {
      for (; next < start + kk; ++next) moments.add(features.row(next).transpose());
      // PPCA fit of frames [start, start + K): covariance = U diag(λ_1..λ_r, σ², …, σ²) Uᵀ
      // with σ² the mean of the discarded eigenvalues (Tipping & Bishop 1999).
      const Eigen::MatrixXd covariance = moments.scatter() / moments.count();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
      const Eigen::VectorXd lambda = solver.eigenvalues().reverse().cwiseMax(0.0);
      const Eigen::MatrixXd u = solver.eigenvectors().rowwise().reverse();
      const int r = dimensionFor(lambda, options.energy);
      const Eigen::Index rest = lambda.size() - r;
      const double floor = 1e-12 * std::max(lambda[0], 1e-300);
      const double noise = rest > 0 ? std::max(lambda.tail(rest).mean(), floor) : floor;
      Eigen::VectorXd inverse(lambda.size());
      for (Eigen::Index i = 0; i < lambda.size(); ++i)
        inverse[i] = 1.0 / (i < r ? std::max(lambda[i], noise) : noise);
      // Mean Mahalanobis distance of the T frames after the fitted block.
      const Eigen::MatrixXd ahead =
          features.middleRows(start + kk, t).rowwise() - moments.mean().transpose();
      const Eigen::MatrixXd projected = ahead * u;
      const double distance =
          (projected.array().square().rowwise() * inverse.transpose().array()).sum() / t;
      h.push_back(distance);
      hold(result.cue.values, start + kk - 1, start + kk - 1 + step, distance);
      const std::size_t m = h.size();
      if (m == 1) valley = distance;
      // A peak at the previous evaluation that rose at least R above the valley before it.
      if (m >= 3 && h[m - 2] >= h[m - 3] && h[m - 2] > h[m - 1] &&
          h[m - 2] - valley >= options.peakRise) {
        cut = start + kk - step - 1;
        break;
      }
      valley = std::min(valley, distance);
    }
    if (cut < 0) break;
    result.cuts.push_back(cut);
    start = cut + 1;
  }
  return result;
}

}  // namespace trajex::segmentation

namespace trajex::segmentation {

SegmentResult segmentByPca(const SegmentInput& in, const SegmentRequest& request) {
  BaselineResult r =
      segmentPca(rotationFeatures(in.skeleton, in.motion), in.motion.fps(), request.pca);
  return {std::move(r.cue), std::move(r.cuts)};
}

SegmentResult segmentByPpca(const SegmentInput& in, const SegmentRequest& request) {
  BaselineResult r =
      segmentPpca(rotationFeatures(in.skeleton, in.motion), in.motion.fps(), request.ppca);
  return {std::move(r.cue), std::move(r.cuts)};
}

}  // namespace trajex::segmentation
