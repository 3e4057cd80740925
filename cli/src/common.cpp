#include "common.h"

#include <filesystem>

#include "trajex/core/error.h"

namespace trajex::cli {

void addTakeOptions(CLI::App& command, TakeOptions& options) {
  command.add_option("FILE", options.file, "Take to read: a .bvh file, or an .amc file")
      ->required();
  command.add_option("--skeleton", options.skeleton,
                     "ASF skeleton of an AMC take (default: the one .asf beside it)");
  command.add_option("--fps", options.fps, "Frame rate of an AMC take (AMC stores none)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

core::io::Take loadTake(const TakeOptions& options) {
  core::io::ReadOptions read;
  read.skeletonPath = options.skeleton;
  read.amcFps = options.fps;
  return core::io::readTake(options.file, read);
}

void checkOutputIsNotInput(const std::string& output, const core::io::Take& take) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string& input : {take.motionPath, take.skeletonPath}) {
    if (!input.empty() && fs::exists(output, ec) && fs::equivalent(output, input, ec))
      throw core::InputError(output, 0, "refusing to overwrite an input file");
  }
}

}  // namespace trajex::cli
