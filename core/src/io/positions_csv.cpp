#include "trajex/core/io/positions_csv.h"

#include <stdexcept>

#include "number_format.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/csv.h"

namespace trajex::core::io {

std::string formatPositionsCsv(const std::vector<std::string>& jointNames,
                               const Trajectories& positions, double frameTime,
                               const PositionsCsvOptions& options) {
  if (static_cast<int>(jointNames.size()) != positions.jointCount())
    throw std::logic_error("one joint name per trajectory is needed");
  std::string out = "frame,time,joint,x,y,z\n";
  out.reserve(out.size() +
              static_cast<std::size_t>(positions.frameCount()) * positions.jointCount() * 64);
  std::vector<std::string> names;
  names.reserve(jointNames.size());
  for (const std::string& name : jointNames) names.push_back(csvField(name));
  for (int f = 0; f < positions.frameCount(); ++f) {
    const int frame = options.firstFrame + f;
    std::string prefix = std::to_string(frame) + ",";
    detail::appendNumber(prefix, frame * frameTime, 10);
    prefix += ',';
    for (int j = 0; j < positions.jointCount(); ++j) {
      out += prefix;
      out += names[j];
      const Eigen::Vector3d p = positions.position(j, f) * options.scale;
      for (int c = 0; c < 3; ++c) {
        out += ',';
        detail::appendNumber(out, p[c], 10);
      }
      out += '\n';
    }
  }
  return out;
}

void writePositionsCsv(const std::string& path, const std::vector<std::string>& jointNames,
                       const Trajectories& positions, double frameTime,
                       const PositionsCsvOptions& options) {
  writeFileAtomically(path, formatPositionsCsv(jointNames, positions, frameTime, options));
}

}  // namespace trajex::core::io
