#pragma once

// The end-point options `stretch` and `exaggerate` share, read into an ops::FitRequest; the
// filter options of `filter`, `exaggerate`, `render` and `plot`; and the CSV formats of the
// filter signals.

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "trajex/core/io/take.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/fit.h"

namespace trajex::cli {

struct FitArgs {
  std::vector<std::string> targets;
  std::string targetsJson;  // {"targets": {"JOINT": [x, y, z], ...}}
  double factor = std::numeric_limits<double>::quiet_NaN();
  std::string joints;
  std::string frames;
  std::string sigmaRange;  // empty: widths chosen to bracket each target
  std::string boundary = "hold";
  double extrapolation = 1.0;
  std::string after = "return";
  std::string blend = "0.3s";
  std::string easeIn = "0.1s";

  bool given() const { return !targets.empty() || !targetsJson.empty() || !std::isnan(factor); }
};
// Adds --target, --targets-json, --stretch, --joints, --frames, --sigma-range, --boundary,
// --extrapolation, --after, --blend, --ease-in.
void addFitOptions(CLI::App& command, FitArgs& args);
ops::FitRequest fitRequest(const FitArgs& args);

struct FilterArgs {
  std::string mode;  // empty: not given
  std::string sigma = "0.1s";
  double amount = std::numeric_limits<double>::quiet_NaN();
  std::string boundary = "reflect";
};
// Adds --mode, --sigma, --amount and (when `withBoundary`) --boundary.
void addFilterOptions(CLI::App& command, FilterArgs& args, const std::string& modeHelp,
                      bool withBoundary = true);
// The request the options describe; the mode defaults to `defaultMode` when not given.
ops::FilterRequest filterRequest(const FilterArgs& args,
                                 core::FilterMode defaultMode = core::FilterMode::Cartoon);

// CSV writers for the filter signals (frames 0-based, time in seconds; row 0 is the take's
// frame `firstFrame`).
void writeResponseCsv(const std::string& path, const core::io::Take& take,
                      const core::Trajectories& response, int firstFrame = 0);
void writeBoneLengthCsv(const std::string& path, const core::io::Take& take,
                        const core::BoneLengthSignals& bones, int firstFrame = 0);

}  // namespace trajex::cli
