#include "trajex/ops/filter.h"

#include <fmt/core.h>

#include <cmath>

#include "trajex/core/error.h"
#include "trajex/ops/options.h"

namespace trajex::ops {

core::FilterParams filterParams(const core::io::Take& take, int frames,
                                const FilterRequest& request) {
  core::FilterParams params = request.params;
  params.fps = take.motion.fps();
  try {
    core::checkFilterWidth(params.sigma, params.fps, frames);
  } catch (const core::InputError& e) {
    throw e.within("--sigma");
  }
  if (!std::isnan(params.amount)) {
    if (!core::choiceRow(request.mode).takesAmount)
      throw core::InputError("--amount", 0,
                             fmt::format("the {} filter has no amount; choose the cartoon filter "
                                         "for one",
                                         core::choiceRow(request.mode).name));
    // The cartoon filter's peak gain is 1 + 0.74·A/σ²: a hundred σ² is a 75-fold boost, far
    // beyond any stylisation and still finite for every take trajex reads.
    const double limit = kMaxAmountOverSigmaSquared * std::pow(params.sigma.seconds(params.fps), 2);
    if (!(std::abs(params.amount) <= limit))
      throw core::InputError("--amount", 0,
                             fmt::format("expected a number from -{0:.3g} to {0:.3g} s² ({1}·σ² "
                                         "for σ = {2:.3g} s), found {3}",
                                         limit, kMaxAmountOverSigmaSquared,
                                         params.sigma.seconds(params.fps), params.amount));
  }
  return params;
}

FilterReport describeFilter(const FilterRequest& request, const core::FilterParams& params) {
  FilterReport r;
  r.mode = request.mode;
  r.sigma = params.sigma;
  r.sigmaFrames = params.sigma.frames(params.fps);
  r.amount = core::choiceRow(request.mode).takesAmount
                 ? (std::isnan(params.amount) ? std::pow(params.sigma.seconds(params.fps), 2)
                                              : params.amount)
                 : std::nan("");
  r.boundary = params.boundary;
  return r;
}

FilterResult filter(const core::io::Take& take, const core::Trajectories& positions,
                    const FilterRequest& request) {
  if (request.range) {
    checkFrameRanges({*request.range}, take.motion.frameCount(), "--frames");
    const core::FrameRange& r = *request.range;
    core::io::Take clip = take;
    clip.motion = take.motion.slice(r.first, r.count());
    core::Trajectories part(positions.jointCount(), r.count());
    part.data() = positions.data().middleRows(r.first, r.count());
    FilterRequest whole = request;
    whole.range.reset();
    FilterResult out = filter(clip, part, whole);
    out.firstFrame = r.first;
    return out;
  }
  const core::FilterParams params = filterParams(take, take.motion.frameCount(), request);
  FilterResult out;
  out.filtered = core::filterTrajectories(positions, request.mode, params);
  if (!out.filtered.data().allFinite())
    throw core::InputError(take.motionPath, 0, "the filtered trajectories are not finite");
  if (request.response)
    out.response = core::logResponse(positions, params.sigma, params.fps, params.boundary);
  const core::BoneLengthSignals bones = core::boneLengths(take.skeleton, positions, out.filtered);
  out.report = describeFilter(request, params);
  out.report.maxBoneChange = bones.maxRelative();
  if (request.boneLengths) out.bones = bones;
  return out;
}

}  // namespace trajex::ops
