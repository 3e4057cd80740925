#include "trajex/ops/report_json.h"

#include <algorithm>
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

json toJson(const SurfaceReport& r) {
  const core::SurfaceFilterReport& f = r.perFrame;
  const double m3 = std::pow(r.metresPerUnit, 3);
  auto scaled = [](const std::vector<double>& v, double by) {
    json a = json::array();
    for (const double x : v) a.push_back(x * by);
    return a;
  };
  double largestOffset = 0;
  for (const double d : f.offset) largestOffset = std::max(largestOffset, std::abs(d));
  json filter = toJson(r.filter);
  filter.erase("bone_length_change_max_relative");  // no joint is filtered
  return {{"file", r.file},
          {"metres_per_unit", r.metresPerUnit},
          {"first_frame", r.firstFrame},
          {"frame_count", r.frames},
          {"vertices", r.vertices},
          {"triangles", r.triangles},
          {"filter", filter},
          {"skinning", core::choiceName(r.skinning)},
          {"keep_volume", r.keepVolume},
          {"volume_change_filtered_max_relative", f.maxFilteredVolumeChange()},
          {"volume_change_max_relative", f.maxVolumeChange()},
          {"offset_max_m", largestOffset * r.metresPerUnit},
          {"flipped_triangle_frames", f.flippedTriangleFrames()},
          {"frames_with_flips", f.framesWithFlips()},
          {"frames",
           {{"volume_skinned_m3", scaled(f.skinnedVolume, m3)},
            {"volume_filtered_m3", scaled(f.filteredVolume, m3)},
            {"volume_m3", scaled(f.volume, m3)},
            {"offset_m", scaled(f.offset, r.metresPerUnit)},
            {"flipped_triangles", f.flipped}}}};
}

json toJson(const FitReport& r) {
  json segments = json::array();
  for (const FitSegmentReport& s : r.segments) {
    json seg = {
        {"first_frame", s.range.first}, {"last_frame", s.range.last}, {"joints", json::array()}};
    for (const JointFitReport& j : s.joints)
      seg["joints"].push_back(
          {{"joint", j.joint},
           {"target", vec(j.fit.target)},
           {"method", core::fitMethodName(j.fit.method)},
           {"target_over_chord", j.fit.goalGain},
           {"widths",
            {j.fit.fromInput ? "input" : j.fit.sigma1.toString(), j.fit.sigma2.toString()}},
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
          {"sigma_range", r.options.sigmaRange ? json{r.options.sigmaRange->first.toString(),
                                                      r.options.sigmaRange->second.toString()}
                                               : json("bracketing each target")},
          {"boundary", core::choiceName(r.options.boundary)},
          {"segments", segments},
          {"max_end_point_error", r.maxEndError}};
}

json toJson(const ExaggerateReport& r, const core::Skeleton& skeleton) {
  json j = {
      {"file", r.file}, {"metres_per_unit", r.metresPerUnit}, {"frames_are_zero_based", true}};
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
    targets.push_back({{"joint", e.joint},
                       {"frame", e.frame},
                       {"end_point_error_after_ik", e.error},
                       {"end_point_error_after_ik_m", e.errorMetres},
                       {"reached", e.reached}});
  j["ik"] = {{"bone_length_change_before_ik_max_relative", s.boneChangeBeforeIk},
             {"bone_length_error_after_ik_max_relative", s.ik.boneLengthError},
             {"tracking_rms", s.trackingRms},
             {"tracking_per_joint", perJoint},
             {"target_end_points", targets},
             {"end_point_tolerance_m", kEndPointToleranceMetres},
             {"end_point_ik_passes", s.endPointPasses},
             {"foot_skate_before_m_per_s", s.ik.footSkateTargets * r.metresPerUnit},
             {"foot_skate_after_m_per_s", s.ik.footSkateResult * r.metresPerUnit},
             {"foot_skate_input_m_per_s", s.ik.footSkateInput * r.metresPerUnit},
             {"foot_skate_measured_over",
              "the input's stance frames and the step off each, horizontal speed"},
             {"foot_move_max_over_input_max", s.ik.footMoveOverInput},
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
            {"metres_per_unit", r.metresPerUnit},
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
          {"metres_per_unit", r.metresPerUnit},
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

namespace {

json gapJson(const GapStats& s, double metresPerUnit) {
  return {{"frames", s.frames},
          {"gap_max", s.max},
          {"gap_mean", s.mean},
          {"gap_max_m", s.max * metresPerUnit},
          {"gap_mean_m", s.mean * metresPerUnit}};
}

}  // namespace

json lengthOutputJson(const std::string& path, core::OutputUnits units,
                      const core::LengthUnit& file) {
  const core::LengthUnit written = core::outputLengthUnit(units, file);
  return {{"file", path},
          {"units", core::choiceName(units)},
          {"metres_per_unit", written.metresPerUnit},
          {"length_known", written.known}};
}

json toJson(const ContactReport& c) {
  auto range = [](int from, int to) { return from <= to ? json{from, to} : json(nullptr); };
  return {{"contact", c.description},
          {"frames", {c.first, c.last}},
          {"blend_in_frames", range(c.blendInFirst, c.first - 1)},
          {"blend_out_frames", range(c.last + 1, c.blendOutLast)},
          {"metres_per_unit", c.metresPerUnit},
          {"length_unit", c.unit},
          {"gap_unit", "file units; *_m in metres"},
          {"before_ik", gapJson(c.before, c.metresPerUnit)},
          {"held", gapJson(c.held, c.metresPerUnit)},
          {"blend", gapJson(c.blend, c.metresPerUnit)},
          {"tolerance_m", c.toleranceMetres},
          {"held_within_tolerance", c.within},
          {"ik_passes", c.ikPasses},
          {"frames_are_zero_based", true}};
}

namespace {

json cutScoreJson(const CutScore& s) {
  return {{"tp", s.tp},         {"fp", s.fp}, {"fn", s.fn}, {"precision", s.precision},
          {"recall", s.recall}, {"f1", s.f1}};
}

json evaluationJson(const segmentation::Evaluation& e) {
  return {{"tp", e.tp},         {"fp", e.fp}, {"fn", e.fn}, {"precision", e.precision},
          {"recall", e.recall}, {"f1", e.f1}};
}

}  // namespace

json toJson(const BenchmarkReport& r) {
  json takes = json::array();
  for (const BenchmarkTakeResult& t : r.takes) {
    json entry = {{"name", t.name},     {"file", t.file},       {"kind", t.kind},
                  {"family", t.family}, {"half", t.half},       {"fps", t.fps},
                  {"frames", t.frames}, {"true_cuts", t.truth}, {"predicted_cuts", t.predicted}};
    if (t.kind == "joined") {
      entry["within_0_5s"] = evaluationJson(t.within05);
      entry["within_1s"] = evaluationJson(t.within1);
    }
    takes.push_back(std::move(entry));
  }
  json families = json::object();
  for (const auto& [name, f] : r.families) {
    json entry = json::object();
    if (f.joinedTakes > 0)
      entry["joined"] = {{"takes", f.joinedTakes},
                         {"within_0_5s", cutScoreJson(f.within05)},
                         {"within_1s", cutScoreJson(f.within1)}};
    if (f.steadyTakes > 0)
      entry["steady"] = {{"takes", f.steadyTakes},
                         {"minutes", f.steadyMinutes},
                         {"cuts", f.steadyCuts},
                         {"false_cuts_per_minute", f.steadyCutsPerMinute}};
    families[name] = std::move(entry);
  }
  return {{"folder", r.folder},
          {"half", r.half},
          {"joined",
           {{"takes", r.joinedTakes},
            {"within_0_5s", cutScoreJson(r.within05)},
            {"within_1s", cutScoreJson(r.within1)}}},
          {"steady",
           {{"takes", r.steadyTakes},
            {"minutes", r.steadyMinutes},
            {"cuts", r.steadyCuts},
            {"false_cuts_per_minute", r.steadyCutsPerMinute}}},
          {"families", families},
          {"takes", takes},
          {"seconds", r.seconds},
          {"frames_are_zero_based", true}};
}

json stretchReport(const FitReport& report, const std::string& file) {
  json j = toJson(report);
  j.erase("mode");
  j["file"] = file;
  j["frames_are_zero_based"] = true;
  return j;
}

json composeReport(const ComposeResult& result, const std::string& scenePath) {
  json characters = json::array(), contacts = json::array();
  for (const ComposedCharacter& c : result.characters)
    characters.push_back({{"name", c.name},
                          {"summary", c.summary},
                          {"frames", c.take.motion.frameCount()},
                          {"metres_per_unit", c.take.skeleton.lengthUnit().metresPerUnit}});
  for (const ContactReport& c : result.contacts) contacts.push_back(toJson(c));
  return {{"scene", scenePath},
          {"characters", characters},
          {"contacts", contacts},
          {"frames_are_zero_based", true}};
}

}  // namespace trajex::ops
