#pragma once

// Every report as JSON, in one place: the command line's --report files, batch records, the
// desktop application and the Python module all write these. Frames are 0-based; lengths are in
// the take's units unless a key says otherwise.

#include <nlohmann/json.hpp>

#include "trajex/core/output_units.h"
#include "trajex/ops/compose.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/fit.h"
#include "trajex/ops/retarget.h"
#include "trajex/ops/segment.h"
#include "trajex/ops/segment_benchmark.h"
#include "trajex/ops/surface.h"

namespace trajex::ops {

nlohmann::json toJson(const FilterReport& report);
nlohmann::json toJson(const FitReport& report);
nlohmann::json toJson(const ExaggerateReport& report, const core::Skeleton& skeleton);
nlohmann::json toJson(const RetargetReport& report);
// Volumes in cubic metres, offsets in metres; per frame: "frames" {"volume_skinned_m3",
// "volume_filtered_m3", "volume_m3", "offset_m", "flipped_triangles"}, arrays over the frames.
nlohmann::json toJson(const SurfaceReport& report);
nlohmann::json toJson(const EvaluateReport& report);
nlohmann::json toJson(const ContactReport& report);
nlohmann::json toJson(const BenchmarkReport& report);

// `trajex stretch --report`: the fit's report with the take's file.
nlohmann::json stretchReport(const FitReport& report, const std::string& file);
// `trajex compose --report`: every character (name, summary, frames) and every contact; the
// command line adds the BVH file it wrote for each character ("bvh").
nlohmann::json composeReport(const ComposeResult& result, const std::string& scenePath);
// A file written in chosen length units (--units): {"file", "units", "metres_per_unit",
// "length_known"}, for the reports of commands whose outputs hold lengths. A report's own
// lengths stay in the take's units (its "metres_per_unit"), whatever the outputs are in.
nlohmann::json lengthOutputJson(const std::string& path, core::OutputUnits units,
                                const core::LengthUnit& file);

// Text of a JSON document as trajex writes it: indented, one newline at the end, bytes that are
// not UTF-8 (names from other systems) replaced rather than an error.
std::string dump(const nlohmann::json& json);

}  // namespace trajex::ops
