#include "trajex/core/trajectory_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "trajex/core/error.h"

namespace trajex::core {

Trajectories seedFilter(const Trajectories& positions, const Sigma& sigma, double fps,
                        Boundary boundary, int first, int count) {
  if (count < 0) count = positions.frameCount() - first;
  checkFilterWidth(sigma, fps, positions.frameCount());
  Trajectories s =
      convolve(positions, seedKernel(sigma, fps), boundary, ConvolutionMethod::Auto, first, count);
  if (count == 0) return s;
  for (int j = 0; j < positions.jointCount(); ++j) {
    const Eigen::RowVector3d shift = positions.joint(j).row(first) - s.joint(j).row(0);
    s.joint(j).rowwise() += shift;
  }
  return s;
}

Trajectories cartoonFilter(const Trajectories& positions, const Sigma& sigma, double amount,
                           double fps, Boundary boundary) {
  if (!std::isfinite(amount)) throw InputError("the cartoon amount must be a finite number");
  Trajectories out = logResponse(positions, sigma, fps, boundary);
  out.data() = positions.data() - amount * out.data();
  return out;
}

Trajectories applySeedFilter(const Trajectories& positions, const FilterParams& p) {
  return seedFilter(positions, p.sigma, p.fps, p.boundary);
}

Trajectories applyCartoonFilter(const Trajectories& positions, const FilterParams& p) {
  return cartoonFilter(positions, p.sigma,
                       std::isnan(p.amount) ? std::pow(p.sigma.seconds(p.fps), 2) : p.amount, p.fps,
                       p.boundary);
}

Trajectories filterTrajectories(const Trajectories& positions, FilterMode mode,
                                const FilterParams& params) {
  const FilterModeRow& row = choiceRow(mode);
  if (!row.takesAmount && !std::isnan(params.amount))
    throw InputError("the " + std::string(row.name) +
                     " filter has no amount; choose the cartoon filter for one");
  return row.apply(positions, params);
}

Trajectories logResponse(const Trajectories& positions, const Sigma& sigma, double fps,
                         Boundary boundary) {
  checkFilterWidth(sigma, fps, positions.frameCount());
  return convolve(positions, logKernel(sigma, fps), boundary);
}

Eigen::MatrixXd responseMagnitude(const Trajectories& response) {
  Eigen::MatrixXd m(response.frameCount(), response.jointCount());
  for (int j = 0; j < response.jointCount(); ++j) m.col(j) = response.joint(j).rowwise().norm();
  return m;
}

BoneLengthSignals boneLengths(const Skeleton& skeleton, const Trajectories& original,
                              const Trajectories& filtered) {
  if (original.jointCount() != skeleton.jointCount() ||
      filtered.jointCount() != skeleton.jointCount() ||
      original.frameCount() != filtered.frameCount())
    throw std::logic_error("boneLengths: trajectories do not match the skeleton or each other");
  const double scale = std::max(skeleton.restHeight(), 1e-300);
  BoneLengthSignals out;
  for (int j = 0; j < skeleton.jointCount(); ++j) {
    const int p = skeleton.parent(j);
    if (p < 0) continue;
    const double rest = (original.joint(j).row(0) - original.joint(p).row(0)).norm();
    if (rest < 1e-6 * scale) continue;
    out.bones.push_back(j);
  }
  const int frames = filtered.frameCount();
  out.length.resize(frames, static_cast<Eigen::Index>(out.bones.size()));
  out.relative.resize(frames, static_cast<Eigen::Index>(out.bones.size()));
  for (std::size_t b = 0; b < out.bones.size(); ++b) {
    const int j = out.bones[b];
    const int p = skeleton.parent(j);
    const Eigen::VectorXd filteredLength = (filtered.joint(j) - filtered.joint(p)).rowwise().norm();
    const Eigen::VectorXd originalLength = (original.joint(j) - original.joint(p)).rowwise().norm();
    out.length.col(b) = filteredLength;
    out.relative.col(b) = filteredLength.cwiseQuotient(originalLength).array() - 1.0;
  }
  return out;
}

}  // namespace trajex::core
