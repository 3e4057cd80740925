#include "trajex/ops/filter.h"

#include <cmath>

#include "trajex/core/error.h"

namespace trajex::ops {

FilterResult filter(const core::io::Take& take, const core::Trajectories& positions,
                    const FilterRequest& request) {
  core::FilterParams params = request.params;
  params.fps = take.motion.fps();
  if (!std::isnan(params.amount) && !std::isfinite(params.amount))
    throw core::InputError("--amount", 0, "expected a finite number");
  FilterResult out;
  try {
    out.filtered = core::filterTrajectories(positions, request.mode, params);
  } catch (const core::InputError& e) {
    // The filter refuses an amount its mode does not take; anything else is the width.
    const bool amountRefused =
        !std::isnan(params.amount) && !core::choiceRow(request.mode).takesAmount;
    throw e.within(amountRefused ? "--amount" : "--sigma");
  }
  if (request.response)
    out.response = core::logResponse(positions, params.sigma, params.fps, params.boundary);
  const core::BoneLengthSignals bones = core::boneLengths(take.skeleton, positions, out.filtered);
  FilterReport& r = out.report;
  r.mode = request.mode;
  r.sigma = params.sigma;
  r.sigmaFrames = params.sigma.frames(params.fps);
  r.amount = core::choiceRow(request.mode).takesAmount
                 ? (std::isnan(params.amount) ? std::pow(params.sigma.seconds(params.fps), 2)
                                              : params.amount)
                 : std::nan("");
  r.boundary = params.boundary;
  r.maxBoneChange = bones.maxRelative();
  if (request.boneLengths) out.bones = bones;
  return out;
}

}  // namespace trajex::ops
