#pragma once

// Options shared by the filtering subcommands (filter, stretch) and their parsing into core
// types, with errors that name the option.

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "trajex/core/endpoint_fit.h"
#include "trajex/core/io/take.h"
#include "trajex/core/trajectory_filter.h"

namespace trajex::cli {

core::Sigma parseSigmaOption(const std::string& option, const std::string& text);
core::Boundary parseBoundaryOption(const std::string& text);
// "a:b", 0-based and inclusive; several separated by commas.
std::vector<core::FrameRange> parseFrameRanges(const std::string& text, int frameCount);
// Joint by name, or an InputError listing the valid names.
int findJoint(const core::Skeleton& skeleton, const std::string& name);
// "JOINT=x,y,z" in file units.
core::EndPointTarget parseTarget(const core::Skeleton& skeleton, const std::string& text);
std::vector<int> parseJointList(const core::Skeleton& skeleton, const std::string& text);

std::vector<std::string> jointNames(const core::Skeleton& skeleton);

// The end-point options shared by `stretch` and `exaggerate`.
struct FitArgs {
  std::vector<std::string> targets;
  std::string targetsJson;  // {"targets": {"JOINT": [x, y, z], ...}}
  double factor = std::numeric_limits<double>::quiet_NaN();
  std::string joints;
  std::string frames;
  std::string sigmaRange = "0.4f,1.0f";
  std::string boundary = "hold";
  double extrapolation = 1.0;

  bool given() const { return !targets.empty() || !targetsJson.empty() || !std::isnan(factor); }
};
// Adds --target, --stretch, --joints, --frames, --sigma-range, --boundary, --extrapolation.
void addFitOptions(CLI::App& command, FitArgs& args, const std::string& boundaryDefault = "hold");
// Runs the end-point fit the options ask for on the take's positions.
core::FitResult runFit(const core::io::Take& take, const core::Trajectories& positions,
                       const FitArgs& args, core::FitOptions& options);
// The per-segment, per-joint part of a fit report.
nlohmann::json fitReport(const core::io::Take& take, const core::Trajectories& positions,
                         const core::FitResult& result, const core::FitOptions& options);

// CSV writers for the filter signals (frames 0-based, time in seconds).
void writeResponseCsv(const std::string& path, const core::io::Take& take,
                      const core::Trajectories& response);
void writeBoneLengthCsv(const std::string& path, const core::io::Take& take,
                        const core::BoneLengthSignals& bones);

}  // namespace trajex::cli
