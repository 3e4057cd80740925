#include "trajex/core/io/trajectories_file.h"

#include <stdexcept>

#include "trajex/core/io/formats.h"
#include "trajex/core/io/positions_csv.h"
#include "trajex/core/io/positions_npy.h"

namespace trajex::core::io {

namespace {
// CSV unless the extension names another: ops::checkOutputs refuses every other extension for
// files, and a character device (/dev/stdout) gets CSV whatever its name.
WriterFormat formatOf(const std::string& path) {
  for (const WriterRow& w : kWriters)
    if (w.kind == OutputKind::Trajectories && w.extension == extensionOf(path)) return w.value;
  return WriterFormat::PositionsCsv;
}
}  // namespace

std::vector<std::string> trajectoriesFiles(const std::string& path) {
  if (extensionOf(path) == ".npy") return {path, jointNamesPathFor(path)};
  return {path};
}

void writeTrajectories(const std::string& path, const std::vector<std::string>& jointNames,
                       const Trajectories& positions, double frameTime,
                       const TrajectoriesFileOptions& options) {
  switch (formatOf(path)) {
    case WriterFormat::PositionsNpy:
      writePositionsNpy(path, jointNames, positions, {.scale = options.scale});
      return;
    case WriterFormat::PositionsCsv:
      writePositionsCsv(path, jointNames, positions, frameTime,
                        {.scale = options.scale, .firstFrame = options.firstFrame});
      return;
    default:
      throw std::logic_error("no trajectories writer for " + path);  // a row without a case
  }
}

}  // namespace trajex::core::io
