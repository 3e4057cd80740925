#include "trajex/ops/report_json.h"

#include <cmath>

namespace trajex::ops {

using nlohmann::json;

namespace {
json vec(const Eigen::Vector3d& v) {
  return json{v.x(), v.y(), v.z()};
}
}  // namespace

std::string dump(const json& j) {
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

json toJson(const FilterReport& r) {
  json j = {{"mode", core::choiceName(r.mode)},
            {"sigma", r.sigma.toString()},
            {"sigma_frames", r.sigmaFrames},
            {"boundary", core::choiceName(r.boundary)},
            {"bone_length_change_max_relative", r.maxBoneChange}};
  if (!std::isnan(r.amount)) j["amount_s2"] = r.amount;
  return j;
}

json toJson(const FitReport& r) {
  json segments = json::array();
  for (const FitSegmentReport& s : r.segments) {
    json seg = {{"first_frame", s.range.first},
                {"last_frame", s.range.last},
                {"body_sigma_weight", s.bodyWeight},
                {"joints", json::array()}};
    for (const JointFitReport& j : s.joints)
      seg["joints"].push_back({{"joint", j.joint},
                               {"target", vec(j.fit.target)},
                               {"method", core::fitMethodName(j.fit.method)},
                               {"sigma_weight", j.fit.weight},
                               {"rotation_deg", j.fit.rotationDeg},
                               {"rotation_axis", vec(j.fit.rotationAxis)},
                               {"scale", j.fit.scale},
                               {"end_point_error", j.fit.endError},
                               {"gains_along_chord", {j.fit.gain1, j.fit.gain2}},
                               {"end_point_line_max_distance_over_chord", j.lineStray}});
    segments.push_back(seg);
  }
  return {{"mode", "end-point fit"},
          {"sigma_range", {r.options.sigma1.toString(), r.options.sigma2.toString()}},
          {"boundary", core::choiceName(r.options.boundary)},
          {"segments", segments},
          {"max_end_point_error", r.maxEndError}};
}

json toJson(const ExaggerateReport& r, const core::Skeleton& skeleton) {
  json j = {{"file", r.file}, {"frames_are_zero_based", true}};
  if (r.filter) {
    j["filter"] = toJson(*r.filter);
    if (!std::isnan(r.filter->amount)) j["amount_s2"] = r.filter->amount;
  }
  if (r.fit) {
    const json fit = toJson(*r.fit);
    j["filter"] = {
        {"mode", fit["mode"]}, {"sigma_range", fit["sigma_range"]}, {"boundary", fit["boundary"]}};
    j["segments"] = fit["segments"];
  }
  const IkSummary& s = r.ik;
  json perJoint = json::object();
  for (int k = 0; k < skeleton.jointCount() && k < static_cast<int>(s.ik.trackingRms.size()); ++k)
    perJoint[skeleton.name(k)] = {{"rms", s.ik.trackingRms[k]}, {"max", s.ik.trackingMax[k]}};
  json targets = json::array();
  for (const EndPointAfterIk& e : s.endPoints)
    targets.push_back(
        {{"joint", e.joint}, {"frame", e.frame}, {"end_point_error_after_ik", e.error}});
  j["ik"] = {{"bone_length_change_before_ik_max_relative", s.boneChangeBeforeIk},
             {"bone_length_error_after_ik_max_relative", s.ik.boneLengthError},
             {"tracking_rms", s.trackingRms},
             {"tracking_per_joint", perJoint},
             {"target_end_points", targets},
             {"foot_skate_before", s.ik.footSkateTargets},
             {"foot_skate_after", s.ik.footSkateResult},
             {"foot_skate_unit", "file units per second while in contact"},
             {"keep_feet", s.keepFeet},
             {"iterations_mean", s.ik.meanIterations},
             {"iterations_max", s.ik.maxIterationsUsed}};
  return j;
}

json toJson(const RetargetReport& r) {
  if (!r.toChild) {
    json pairs = json::object();
    for (const auto& [from, to] : r.skeleton.pairs) pairs[from] = to;
    return {{"file", r.file},
            {"target_skeleton", r.targetSkeleton},
            {"joint_pairs", pairs},
            {"scale", r.skeleton.scale},
            {"method", core::choiceName(r.method)},
            {"root_progress_gap_end", r.skeleton.progressGapEnd},
            {"tracking_rms", r.skeleton.trackingRms},
            {"foot_skate", r.skeleton.footSkate},
            {"bone_length_error_after_ik_max_relative", r.skeleton.boneLengthError}};
  }
  const core::RetargetReport& p = r.child;
  auto gait = [](const core::GaitReport& g) {
    return json{{"foot_skate_m_per_s", g.footSkate},
                {"stance_foot_height_m", g.stanceHeight},
                {"contact_onsets", g.contactOnsets}};
  };
  return {{"file", r.file},
          {"method", core::choiceName(r.method)},
          {"child_age_years", r.childAge},
          {"child_stature_m", p.targetStature},
          {"child_standing_stature_m", p.childStandingStature},
          {"child_leg_m", p.childLegLength},
          {"source_stature_m", p.sourceStature},
          {"source_standing_stature_m", p.sourceStandingStature},
          {"source_leg_m", p.sourceLegLength},
          {"leg_ratio", p.legRatio},
          {"velocity_ratio", p.velocityRatio},
          {"time_scale", p.timeScale},
          {"child", gait(p.child)},
          {"source", gait(p.source)},
          {"stance_hover_m", p.stanceHover},
          {"contact_onsets_unmatched", p.onsetsUnmatched},
          {"contact_onset_offset_max_frames", p.onsetOffsetMaxFrames},
          {"contact_onset_offset_mean_frames", p.onsetOffsetMeanFrames},
          {"progress_gap_max_m", p.progressGapMax},
          {"progress_gap_end_m", p.progressGapEnd},
          {"progress_gap_10s_m", p.progressGap10s >= 0 ? json(p.progressGap10s) : json(nullptr)},
          {"bone_length_error_after_ik_max_relative", p.boneLengthError},
          {"frames_are_zero_based", true},
          {"sources",
           "proportions: Snyder et al. 1977, Fredriks et al. 2005, Drillis & Contini 1966 "
           "(Winter 2009); statures: CDC 2000; speed ratio: Froude scaling (Alexander 1984, "
           "Minetti 2001), checked against Hausdorff et al. 1999"}};
}

json toJson(const EvaluateReport& r) {
  const segmentation::Evaluation& e = r.evaluation;
  json pairs = json::array();
  for (const auto& [t, p] : e.matched) pairs.push_back({{"true", t}, {"predicted", p}});
  return {{"trial", r.trial},
          {"tolerance_s", r.toleranceS},
          {"precision", e.precision},
          {"recall", e.recall},
          {"f1", e.f1},
          {"tp", e.tp},
          {"fp", e.fp},
          {"fn", e.fn},
          {"matched", pairs},
          {"missed", e.missed},
          {"spurious", e.spurious},
          {"frames_are_zero_based", true}};
}

json toJson(const ContactReport& c) {
  return {{"contact", c.description},
          {"gap_before_max", c.gapBeforeMax},
          {"gap_before_mean", c.gapBeforeMean},
          {"gap_after_max", c.gapAfterMax},
          {"gap_after_mean", c.gapAfterMean}};
}

}  // namespace trajex::ops
