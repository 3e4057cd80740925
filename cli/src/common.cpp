#include "common.h"

namespace trajex::cli {

void addTakeOptions(CLI::App& command, ops::LoadRequest& take) {
  command
      .add_option("FILE", take.file,
                  "Take to read (" + core::io::takeFilePatterns() + "; an AMC with its ASF)")
      ->required();
  command.add_option("--skeleton", take.skeleton,
                     "ASF skeleton of an AMC take (default: the one .asf beside it)");
  command.add_option("--fps", take.fps, "Frame rate of an AMC take (AMC stores none)")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e5));
}

}  // namespace trajex::cli
