#pragma once

// Joint trajectories written in the format the output's extension names (formats.h): CSV
// (positions_csv.h) or a NumPy array with its joint names beside it (positions_npy.h).

#include <string>
#include <vector>

#include "trajex/core/trajectories.h"

namespace trajex::core::io {

struct TrajectoriesFileOptions {
  double scale = 1.0;  // multiplies x, y, z (e.g. metres per file unit)
  int firstFrame = 0;  // CSV: the frame number of row 0 (an array's rows are numbered from 0)
};

// The files a trajectories output at `path` makes: `path`, and for .npy its joint names.
std::vector<std::string> trajectoriesFiles(const std::string& path);

// Writes by the extension of `path`: .npy, otherwise CSV (ops::checkOutputs refuses other
// extensions before anything is computed; a character device such as /dev/stdout gets CSV).
void writeTrajectories(const std::string& path, const std::vector<std::string>& jointNames,
                       const Trajectories& positions, double frameTime,
                       const TrajectoriesFileOptions& options = {});

}  // namespace trajex::core::io
