#pragma once

// The options that choose and tune a segmentation method, shared by `segment` and
// `segment-eval --benchmark`, so both cut a take the same way from the same words; ops reads
// them into a request (trajex/ops/request_args.h), as it does the Python module's keywords.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "trajex/ops/request_args.h"

namespace trajex::cli {

using ops::SegmentMethodArgs;
using ops::segmentRequest;

// Adds --method, --sigma, --window, --spread-floor, --pose-floor,
// --min-length, --threshold, --prominence,
// --vote, --votes,
// --pca-ksigma and --ppca-rise.
void addSegmentMethodOptions(CLI::App& command, SegmentMethodArgs& args);

}  // namespace trajex::cli
