#pragma once

// Values users type — filter widths, frame ranges, end-point targets, joint lists — parsed into
// core types with errors that name the option (or JSON field) they came from. Front ends call
// these and nothing else to read such values.

#include <string>
#include <vector>

#include "trajex/core/endpoint_fit.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/skeleton.h"

namespace trajex::ops {

core::Sigma parseSigma(const std::string& text, const std::string& option);
// A duration in seconds written as a width with its unit, "3s".
double parseSeconds(const std::string& text, const std::string& option);
// "a:b" 0-based inclusive, several separated by commas; checked against the take by the
// operation (checkFrameRanges).
std::vector<core::FrameRange> parseFrameRanges(const std::string& text, const std::string& option);
void checkFrameRanges(const std::vector<core::FrameRange>& ranges, int frameCount,
                      const std::string& option);
// "a,b,c" (empty parts skipped).
std::vector<std::string> splitList(const std::string& text);
// A joint by name, or an InputError naming `option` and listing the take's joints.
int findJoint(const core::Skeleton& skeleton, const std::string& name, const std::string& option);
std::vector<int> findJoints(const core::Skeleton& skeleton, const std::vector<std::string>& names,
                            const std::string& option);

// An end point by joint name, in the take's length units.
struct NamedTarget {
  std::string joint;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::string where = "--target";  // what gave it, for messages: the option or file: JSON path
};
// "JOINT=x,y,z".
NamedTarget parseTarget(const std::string& text, const std::string& option);
// {"targets": {"JOINT": [x, y, z], ...}} from a file.
std::vector<NamedTarget> readTargetsFile(const std::string& path);
// The same from the file's text; errors name `path`.
std::vector<NamedTarget> parseTargets(const std::string& text, const std::string& path);

// A finite number, or an InputError naming the option.
double finiteNumber(double value, const std::string& option);

}  // namespace trajex::ops
