#include "trajex/ops/request_args.h"

#include <fmt/format.h>

#include "trajex/core/error.h"
#include "trajex/ops/options.h"

namespace trajex::ops {

double numberWithin(double value, Bounds bounds, const std::string& option) {
  if (!(value >= bounds.lo && value <= bounds.hi))
    throw core::InputError(
        option, 0,
        fmt::format("expected a number from {} to {}, found {}", bounds.lo, bounds.hi, value));
  return value;
}

double parseDurationOrZero(const std::string& text, const std::string& option) {
  const std::string trimmed = text.substr(0, text.find_last_not_of(' ') + 1);
  if (trimmed == "0" || trimmed == "0s") return 0;
  return parseSeconds(text, option);
}

core::FrameRange parseFrameRange(const std::string& text, const std::string& option) {
  const std::vector<core::FrameRange> ranges = parseFrameRanges(text, option);
  if (ranges.size() != 1) throw core::InputError(option, 0, "expected one frame range a:b");
  return ranges.front();
}

FitRequest fitRequest(const FitArgs& a) {
  FitRequest r;
  if (!a.sigmaRange.empty()) {
    const auto comma = a.sigmaRange.find(',');
    if (comma == std::string::npos)
      throw core::InputError("--sigma-range", 0, "expected two widths such as 0.4f,1.0f");
    r.options.sigmaRange =
        core::SigmaRange{parseSigma(a.sigmaRange.substr(0, comma), "--sigma-range"),
                         parseSigma(a.sigmaRange.substr(comma + 1), "--sigma-range")};
  }
  r.options.boundary = core::parseChoice<core::Boundary>(a.boundary, "--boundary");
  r.options.extrapolation = numberWithin(a.extrapolation, kExtrapolationBounds, "--extrapolation");
  r.options.after = core::parseChoice<core::AfterEdit>(a.after, "--after");
  r.options.blendS = parseDurationOrZero(a.blend, "--blend");
  r.options.easeInS = parseDurationOrZero(a.easeIn, "--ease-in");
  if (!a.frames.empty()) r.ranges = parseFrameRanges(a.frames, "--frames");
  for (const std::string& t : a.targets) r.targets.push_back(parseTarget(t, "--target"));
  if (!a.targetsJson.empty())
    for (const NamedTarget& t : readTargetsFile(a.targetsJson)) r.targets.push_back(t);
  for (const NamedTarget& t : a.targetPoints) r.targets.push_back(t);
  if (!r.targets.empty() && !std::isnan(a.factor))
    throw core::InputError("--stretch", 0,
                           "give either end-point targets or --stretch K, not both");
  if (!a.joints.empty() && std::isnan(a.factor))
    throw core::InputError("--joints", 0, "chooses the joints of --stretch K; give --stretch");
  r.stretch = a.factor;
  r.joints = splitList(a.joints);
  return r;
}

FilterRequest filterRequest(const FilterArgs& a, core::FilterMode defaultMode) {
  FilterRequest r;
  r.mode = a.mode.empty() ? defaultMode : core::parseChoice<core::FilterMode>(a.mode, "--mode");
  r.params.sigma = parseSigma(a.sigma, "--sigma");
  r.params.amount = a.amount;
  r.params.boundary = core::parseChoice<core::Boundary>(a.boundary, "--boundary");
  return r;
}

ExaggerateRequest exaggerateRequest(const ExaggerateArgs& a) {
  ExaggerateRequest request;
  const bool whole = !std::isnan(a.filter.amount) || !a.filter.mode.empty();
  if (whole == a.fit.given())
    throw core::InputError("exaggerate", 0,
                           "choose one: --target JOINT=x,y,z, --stretch K, or a whole-take filter "
                           "(--amount A [--mode cartoon] or --mode seed, with --sigma)");
  if (whole)
    request.filter = filterRequest(a.filter);
  else
    request.fit = fitRequest(a.fit);
  request.keepFeet = a.keepFeet;
  request.jointLimits = a.jointLimits;
  request.threads = static_cast<int>(numberWithin(a.threads, kThreadsBounds, "--threads"));
  return request;
}

SurfaceRequest surfaceRequest(const ExaggerateArgs& a) {
  const FitArgs& fit = a.fit;
  if (!fit.targets.empty() || !fit.targetsJson.empty() || !fit.targetPoints.empty() ||
      !std::isnan(fit.factor))
    throw core::InputError("--surface", 0,
                           "the surface is exaggerated by a whole-take filter (--amount A "
                           "[--mode cartoon] or --mode seed, with --sigma); end points "
                           "(--target, --targets-json, --stretch) move joints");
  if (std::isnan(a.filter.amount) && a.filter.mode.empty())
    throw core::InputError("--surface", 0,
                           "expected a filter: --amount A [--mode cartoon] or --mode seed, with "
                           "--sigma");
  if (a.keepFeet || a.jointLimits)
    throw core::InputError(a.keepFeet ? "--keep-feet" : "--joint-limits", 0,
                           "a surface exaggeration runs no IK; the skeleton moves as captured");
  SurfaceRequest r;
  r.filter = filterRequest(a.filter);
  if (!fit.frames.empty()) r.filter.range = parseFrameRange(fit.frames, "--frames");
  r.keepVolume = a.surface.keepVolume;
  r.skinning = core::parseChoice<core::Skinning>(a.surface.skinning, "--skinning");
  return r;
}

RetargetRequest retargetRequest(const RetargetArgs& a) {
  RetargetRequest r;
  if (a.to.empty())
    throw core::InputError("--to", 0, "expected child or a skeleton file (.bvh or .asf)");
  if (a.to != "child") r.skeletonFile = a.to;
  r.mapFile = a.map;
  r.age = a.age;
  r.height = a.height;
  r.method = core::parseChoice<core::RetargetMethod>(a.method, "--method");
  if (a.velocityRatio != 0)
    r.velocityRatio = numberWithin(a.velocityRatio, kVelocityRatioBounds, "--velocity-ratio");
  if (a.sourceHeight != 0)
    r.sourceHeight = numberWithin(a.sourceHeight, kSourceHeightBounds, "--source-height");
  return r;
}

segmentation::SegmentRequest segmentRequest(const SegmentMethodArgs& a) {
  segmentation::SegmentRequest request;
  request.method = core::parseChoice<segmentation::SegmentMethod>(a.method, "--method");
  request.pca = a.pca;
  request.pca.kSigma = numberWithin(a.pca.kSigma, kPcaKSigmaBounds, "--pca-ksigma");
  request.ppca = a.ppca;
  request.ppca.peakRise = numberWithin(a.ppca.peakRise, kPpcaRiseBounds, "--ppca-rise");
  if (core::choiceRow(request.method).readsFilterResponse) {
    request.cue.sigmas.clear();
    for (const std::string& s : a.sigmas) request.cue.sigmas.push_back(parseSigma(s, "--sigma"));
    for (double w : a.windows) numberWithin(w, kWindowBounds, "--window");
    request.cue.windowsS = a.windows;
    request.cue.spreadFloor = numberWithin(a.spreadFloor, kSpreadFloorBounds, "--spread-floor");
    request.cue.poseFloor = numberWithin(a.poseFloor, kSpreadFloorBounds, "--pose-floor");
    request.cuts.minSegmentS = parseSeconds(a.minLength, "--min-length");
    request.cuts.threshold = numberWithin(a.threshold, kCutScoreBounds, "--threshold");
    request.cuts.prominence = numberWithin(a.prominence, kCutScoreBounds, "--prominence");
    request.cuts.transitions.join = !a.keepTransitions;
    request.vote = a.vote;
    request.voting = {static_cast<int>(numberWithin(a.votes, kVotesBounds, "--votes")), 0.5};
  }
  return request;
}

}  // namespace trajex::ops
