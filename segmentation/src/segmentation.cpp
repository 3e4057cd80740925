#include "trajex/segmentation/segmentation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trajex/core/error.h"
#include "trajex/core/limits.h"
#include "trajex/core/trajectory_filter.h"
#include "trajex/segmentation/pose_features.h"

namespace trajex::segmentation {

namespace {

// Each column divided by its median, then log(1 + x); columns that never move are dropped.
void normalise(Eigen::MatrixXd& m) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    Eigen::VectorXd v = m.col(c);
    if (v.size() == 0) continue;
    double* mid = v.data() + v.size() / 2;
    std::nth_element(v.data(), mid, v.data() + v.size());
    const double median = *mid;
    if (median > 0)
      m.col(c) = (m.col(c).array() / median).log1p().matrix();
    else
      m.col(c).setZero();
  }
}

}  // namespace

std::vector<double> shiftSignificance(const Eigen::MatrixXd& features, int window,
                                      double spreadFloor) {
  const int n = static_cast<int>(features.rows());
  const Eigen::Index d = features.cols();
  std::vector<double> out(n, 0.0);
  if (window < 1 || d == 0) return out;
  // Running sums of x and x² make every frame O(features) whatever the window. Features are
  // log1p values of order 1, so the sums stay far from where their differences lose digits.
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(n + 1, d), sumSq = Eigen::MatrixXd::Zero(n + 1, d);
  for (int f = 0; f < n; ++f) {
    sum.row(f + 1) = sum.row(f) + features.row(f);
    sumSq.row(f + 1) = sumSq.row(f) + features.row(f).cwiseAbs2();
  }
  const int least = std::max(1, window / 2);
  const double floor2 = spreadFloor * spreadFloor;
  const double dims = static_cast<double>(d);
  for (int f = least; f + least <= n; ++f) {
    const int lo = std::max(0, f - window), hi = std::min(n, f + window);
    const double nb = f - lo, na = hi - f;
    const Eigen::RowVectorXd mb = (sum.row(f) - sum.row(lo)) / nb;
    const Eigen::RowVectorXd ma = (sum.row(hi) - sum.row(f)) / na;
    const double vb = ((sumSq.row(f) - sumSq.row(lo)) / nb - mb.cwiseAbs2()).sum();
    const double va = ((sumSq.row(hi) - sumSq.row(f)) / na - ma.cwiseAbs2()).sum();
    const double spread = std::max(0.0, 0.5 * (va + vb)) / dims + floor2;
    out[f] = std::sqrt((ma - mb).squaredNorm() / dims / spread);
  }
  return out;
}

Eigen::MatrixXd cueFeatures(const core::Skeleton& skeleton, const core::Trajectories& positions,
                            double fps, CueKind kind, const std::vector<core::Sigma>& sigmas) {
  if (sigmas.empty()) throw core::InputError("give at least one filter width");
  std::vector<Eigen::MatrixXd> blocks;
  for (const core::Sigma& sigma : sigmas) {
    if (kind != CueKind::Bones) {
      blocks.push_back(core::responseMagnitude(core::logResponse(positions, sigma, fps)));
      normalise(blocks.back());
    }
    if (kind == CueKind::Bones || kind == CueKind::Combined) {
      const core::Trajectories filtered =
          core::cartoonFilter(positions, sigma, std::pow(sigma.seconds(fps), 2), fps);
      blocks.push_back(core::boneLengths(skeleton, positions, filtered).relative.cwiseAbs());
      normalise(blocks.back());
    }
  }
  Eigen::Index cols = 0;
  for (const auto& b : blocks) cols += b.cols();
  Eigen::MatrixXd all(positions.frameCount(), cols);
  Eigen::Index at = 0;
  for (const auto& b : blocks) {
    all.middleCols(at, b.cols()) = b;
    at += b.cols();
  }
  return all;
}

std::vector<double> meanSignificance(const std::vector<FeatureGroup>& groups,
                                     const std::vector<double>& windowsS, double fps) {
  if (windowsS.empty()) throw core::InputError("give at least one window length");
  std::vector<double> mean(groups.empty() ? 0 : static_cast<std::size_t>(groups[0].features.rows()),
                           0.0);
  const double terms = static_cast<double>(groups.size() * windowsS.size());
  for (const FeatureGroup& g : groups)
    for (double w : windowsS) {
      const int window = static_cast<int>(std::lround(w * fps));
      const std::vector<double> t = shiftSignificance(g.features, window, g.spreadFloor);
      for (std::size_t f = 0; f < t.size() && f < mean.size(); ++f) mean[f] += t[f] / terms;
    }
  return mean;
}

Cue computeCue(const core::Skeleton& skeleton, const core::Trajectories& positions, double fps,
               const CueOptions& options) {
  std::vector<FeatureGroup> groups;
  groups.push_back(
      {cueFeatures(skeleton, positions, fps, options.kind, options.sigmas), options.spreadFloor});
  if (options.kind == CueKind::Body)
    if (auto pose = poseFeatures(skeleton, positions, fps))
      groups.push_back({std::move(*pose), options.poseFloor});
  static constexpr const char* kNames[] = {"log", "bones", "combined", "body"};
  return {kNames[static_cast<int>(options.kind)], meanSignificance(groups, options.windowsS, fps)};
}

std::vector<int> findCuts(const Cue& cue, double fps, const CutOptions& options) {
  const auto& v = cue.values;
  const int n = static_cast<int>(v.size());
  // In frames, at most the take's: a longer minimum cannot be met anyway (and would overflow).
  const int gap = static_cast<int>(
      std::clamp(std::round(options.minSegmentS * fps), 1.0, static_cast<double>(std::max(n, 1))));
  std::vector<std::pair<double, int>> peaks;
  // Prominence walks out from every peak; only when it is asked for.
  const std::vector<double> prominence =
      options.prominence > 0 ? peakProminence(v) : std::vector<double>();
  for (int f = 1; f + 1 < n; ++f)
    if (v[f] >= v[f - 1] && v[f] > v[f + 1] && v[f] >= options.threshold &&
        (prominence.empty() || prominence[f] >= options.prominence))
      peaks.emplace_back(v[f], f);
  std::sort(peaks.begin(), peaks.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> cuts;
  for (const auto& peak : peaks) {
    const int f = peak.second;  // a plain variable: clang 14 cannot capture structured bindings
    if (f < gap - 1 || f > n - 1 - gap)
      continue;  // segments at the ends are at least `gap` long too
    if (std::all_of(cuts.begin(), cuts.end(), [&](int c) { return std::abs(c - f) >= gap; }))
      cuts.push_back(f);
  }
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

std::vector<double> peakProminence(const std::vector<double>& v) {
  const int n = static_cast<int>(v.size());
  std::vector<double> out(n, 0.0);
  // Walk out from each local maximum until a higher value or the end, keeping the lowest value
  // on the way: O(frames × distance to a higher peak), small for the few peaks a cue has.
  for (int f = 1; f + 1 < n; ++f) {
    if (!(v[f] >= v[f - 1] && v[f] > v[f + 1])) continue;
    double leftLow = v[f], rightLow = v[f];
    int i = f - 1;
    for (; i >= 0 && v[i] <= v[f]; --i) leftLow = std::min(leftLow, v[i]);
    const bool higherLeft = i >= 0;
    i = f + 1;
    for (; i < n && v[i] <= v[f]; ++i) rightLow = std::min(rightLow, v[i]);
    const bool higherRight = i < n;
    // The key col is on the side of a higher peak; with none on either side the peak is the
    // take's highest and its prominence is its height above the lowest point.
    double col;
    if (higherLeft && higherRight)
      col = std::max(leftLow, rightLow);
    else if (higherLeft)
      col = leftLow;
    else if (higherRight)
      col = rightLow;
    else
      col = std::min(leftLow, rightLow);
    out[f] = v[f] - col;
  }
  return out;
}

Cue meanCue(const std::vector<Cue>& cues) {
  Cue out{"vote", {}};
  if (cues.empty()) return out;
  out.values.assign(cues.front().values.size(), 0.0);
  for (const Cue& c : cues)
    for (std::size_t f = 0; f < out.values.size() && f < c.values.size(); ++f)
      out.values[f] += c.values[f] / static_cast<double>(cues.size());
  return out;
}

std::vector<int> voteCuts(const std::vector<Cue>& cues, double fps, const CutOptions& cutOptions,
                          const VoteOptions& voteOptions) {
  const int needed =
      voteOptions.votes > 0 ? voteOptions.votes : static_cast<int>(cues.size()) / 2 + 1;
  const int tolerance = static_cast<int>(std::lround(voteOptions.toleranceS * fps));
  std::vector<std::pair<int, int>> votes;  // frame, scale
  for (std::size_t s = 0; s < cues.size(); ++s)
    for (int c : findCuts(cues[s], fps, cutOptions)) votes.emplace_back(c, static_cast<int>(s));
  std::sort(votes.begin(), votes.end());
  // Runs of votes each within the tolerance of the run's first; a scale counts once per run.
  std::vector<int> cuts;
  for (std::size_t i = 0; i < votes.size();) {
    std::size_t j = i;
    while (j < votes.size() && votes[j].first - votes[i].first <= tolerance) ++j;
    std::vector<int> scales, frames;
    for (std::size_t k = i; k < j; ++k) {
      frames.push_back(votes[k].first);
      if (std::find(scales.begin(), scales.end(), votes[k].second) == scales.end())
        scales.push_back(votes[k].second);
    }
    if (static_cast<int>(scales.size()) >= needed) cuts.push_back(frames[frames.size() / 2]);
    i = j;
  }
  return cuts;
}

std::vector<Segment> segmentsFromCuts(const std::vector<int>& cuts, int frames, const Cue& cue) {
  std::vector<Segment> out;
  int first = 0;
  for (int c : cuts) {
    out.push_back({first, c, c < static_cast<int>(cue.values.size()) ? cue.values[c] : 0, {}});
    first = c + 1;
  }
  if (frames > 0) out.push_back({first, frames - 1, 0.0, {}});
  return out;
}

Evaluation evaluateCuts(const std::vector<int>& truthIn, const std::vector<int>& predictedIn,
                        int tolerance) {
  Evaluation e;
  // A cut listed twice is one cut.
  auto distinct = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  const std::vector<int> truth = distinct(truthIn), predicted = distinct(predictedIn);
  struct Pair {
    int distance, t, p;
  };
  // Count the candidate pairs first (both lists sorted: a sliding window), so that files with
  // millions of cuts within the tolerance are refused before the pairs are stored.
  double candidates = 0;
  for (std::size_t t = 0, lo = 0, hi = 0; t < truth.size(); ++t) {
    while (lo < predicted.size() && predicted[lo] < 0LL + truth[t] - tolerance) ++lo;
    hi = std::max(hi, lo);
    while (hi < predicted.size() && predicted[hi] <= 0LL + truth[t] + tolerance) ++hi;
    candidates += static_cast<double>(hi - lo);
  }
  core::checkMemory(candidates * sizeof(Pair), "matching the cuts");
  std::vector<Pair> pairs;
  pairs.reserve(static_cast<std::size_t>(candidates));
  for (std::size_t t = 0, lo = 0; t < truth.size(); ++t) {
    while (lo < predicted.size() && predicted[lo] < 0LL + truth[t] - tolerance) ++lo;
    for (std::size_t p = lo; p < predicted.size() && predicted[p] <= 0LL + truth[t] + tolerance;
         ++p)
      pairs.push_back(
          {std::abs(truth[t] - predicted[p]), static_cast<int>(t), static_cast<int>(p)});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.distance != b.distance ? a.distance < b.distance
                                    : (a.t != b.t ? a.t < b.t : a.p < b.p);
  });
  std::vector<char> usedT(truth.size(), 0), usedP(predicted.size(), 0);
  for (const Pair& pr : pairs) {
    if (usedT[pr.t] || usedP[pr.p]) continue;
    usedT[pr.t] = usedP[pr.p] = 1;
    e.matched.emplace_back(truth[pr.t], predicted[pr.p]);
  }
  std::sort(e.matched.begin(), e.matched.end());
  for (std::size_t t = 0; t < truth.size(); ++t)
    if (!usedT[t]) e.missed.push_back(truth[t]);
  for (std::size_t p = 0; p < predicted.size(); ++p)
    if (!usedP[p]) e.spurious.push_back(predicted[p]);
  e.tp = static_cast<int>(e.matched.size());
  e.fp = static_cast<int>(e.spurious.size());
  e.fn = static_cast<int>(e.missed.size());
  e.precision =
      predicted.empty() ? 0 : static_cast<double>(e.tp) / static_cast<double>(predicted.size());
  e.recall = truth.empty() ? 0 : static_cast<double>(e.tp) / static_cast<double>(truth.size());
  e.f1 = e.precision + e.recall > 0 ? 2 * e.precision * e.recall / (e.precision + e.recall) : 0;
  return e;
}

}  // namespace trajex::segmentation
