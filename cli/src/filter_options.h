#pragma once

// Options shared by the filtering subcommands (filter, stretch) and their parsing into core
// types, with errors that name the option.

#include <CLI/CLI.hpp>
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

// CSV writers for the filter signals (frames 0-based, time in seconds).
void writeResponseCsv(const std::string& path, const core::io::Take& take,
                      const core::Trajectories& response);
void writeBoneLengthCsv(const std::string& path, const core::io::Take& take,
                        const core::BoneLengthSignals& bones);

}  // namespace trajex::cli
