#pragma once

// The PNG that `trajex render` and `trajex plot` draw: written to -o, or compared with a
// baseline (--compare), which makes a render test one command line.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "trajex/vis/image_compare.h"

class vtkImageData;

namespace trajex::cli {

struct CompareOptions {
  std::string baseline;  // --compare BASELINE.png; empty: just write -o
  double tolerance = vis::kRenderTolerance;
};

// Adds -o/--output (bound to `output`, required unless --compare is given), --compare and
// --tolerance to a subcommand.
void addImageOutputOptions(CLI::App& command, std::string& output, CompareOptions& compare,
                           const std::string& outputHelp);

// Writes `image` to `output`, or, with --compare, checks it against the baseline. Returns the
// exit code:
//  0  written; or within the tolerance of the baseline (and written to `output` if given); or,
//     with TRAJEX_UPDATE_BASELINES=1, a baseline that was missing, unreadable or off has been
//     rewritten (atomically; one that matches is left as it is, so only changes need a look).
//  1  blank, another size than the baseline, or an error above the tolerance: the image is
//     written to `output` (default ./<baseline name>.actual.png) and the difference image beside
//     it (<output name>.diff.png, default ./<baseline name>.diff.png), and one line on stderr
//     names the baseline, the error, the tolerance and both files.
// A missing or unreadable baseline, or an output path that is an input or the baseline, is an
// InputError (exit 2). `what` describes the image for the printed line, e.g. "640x360, frame 40".
int writeImageOutput(const std::string& output, const CompareOptions& compare, vtkImageData* image,
                     const std::vector<std::string>& inputs, const std::string& what);

}  // namespace trajex::cli
