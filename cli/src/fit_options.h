#pragma once

// The end-point options `stretch` and `exaggerate` share and the filter options of `filter`,
// `exaggerate`, `render` and `plot`, bound to the structs that ops reads into requests
// (trajex/ops/request_args.h, which the Python module fills from keyword arguments); and the
// CSV formats of the filter signals.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "trajex/core/io/take.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/fit.h"
#include "trajex/ops/request_args.h"

namespace trajex::cli {

using ops::FitArgs;
using ops::fitRequest;
// Adds --target, --targets-json, --stretch, --joints, --frames, --sigma-range, --boundary,
// --extrapolation, --after, --blend, --ease-in.
void addFitOptions(CLI::App& command, FitArgs& args);

using ops::FilterArgs;
using ops::filterRequest;
// Adds --mode, --sigma, --amount and (when `withBoundary`) --boundary.
void addFilterOptions(CLI::App& command, FilterArgs& args, const std::string& modeHelp,
                      bool withBoundary = true);

// CSV writers for the filter signals (frames 0-based, time in seconds; row 0 is the take's
// frame `firstFrame`).
void writeResponseCsv(const std::string& path, const core::io::Take& take,
                      const core::Trajectories& response, int firstFrame = 0);
void writeBoneLengthCsv(const std::string& path, const core::io::Take& take,
                        const core::BoneLengthSignals& bones, int firstFrame = 0);

}  // namespace trajex::cli
