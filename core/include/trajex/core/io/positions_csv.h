#pragma once

// Trajectory CSV: one row per frame and joint, header exactly `frame,time,joint,x,y,z`.
// Frames are 0-based, time = frame × frame time in seconds, joints by name.

#include <string>
#include <vector>

#include "trajex/core/trajectories.h"

namespace trajex::core::io {

struct PositionsCsvOptions {
  double scale = 1.0;  // multiplies x, y, z (e.g. metres per file unit)
  int firstFrame = 0;  // frame number of row 0 of the trajectories
};

std::string formatPositionsCsv(const std::vector<std::string>& jointNames,
                               const Trajectories& positions, double frameTime,
                               const PositionsCsvOptions& options = {});
void writePositionsCsv(const std::string& path, const std::vector<std::string>& jointNames,
                       const Trajectories& positions, double frameTime,
                       const PositionsCsvOptions& options = {});

}  // namespace trajex::core::io
