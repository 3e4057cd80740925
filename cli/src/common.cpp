#include "common.h"

#include <fmt/core.h>

#include <cmath>
#include <limits>

#include "trajex/core/error.h"
#include "trajex/core/io/take_writer.h"

namespace trajex::cli {

namespace {
CLI::Validator numberCheck(double lo, double hi, bool openLow, const std::string& what) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < lo || v > hi ||
            (openLow && v == lo))
          return fmt::format("expected {}, found '{}'", what, text);
        return {};
      },
      "NUMBER");
}
}  // namespace

CLI::Validator numberFrom(double lo, double hi) {
  return numberCheck(lo, hi, false, fmt::format("a number from {} to {}", lo, hi));
}

CLI::Validator finiteNumber() {
  const double big = std::numeric_limits<double>::max();
  return numberCheck(-big, big, false, "a finite number");
}

CLI::Validator nonNegativeNumber() {
  return numberCheck(0, std::numeric_limits<double>::max(), false, "a finite number from 0");
}

CLI::Validator positiveNumber() {
  return numberCheck(0, std::numeric_limits<double>::max(), true, "a finite number above 0");
}

void addTakeOptions(CLI::App& command, ops::LoadRequest& take) {
  command
      .add_option("FILE", take.file,
                  "Take to read (" + core::io::takeFilePatterns() + "; an AMC with its ASF)")
      ->required();
  command.add_option("--skeleton", take.skeleton,
                     "ASF skeleton of an AMC take (default: the one .asf beside it)");
  command.add_option("--fps", take.fps, "Frame rate of an AMC take (AMC stores none)")
      ->capture_default_str()
      ->check(numberFrom(ops::kFrameRateBounds));
}

CLI::Option* addUnitsOption(CLI::App& command, std::string& units, const std::string& what) {
  return addChoiceOption<core::OutputUnits>(command, "--units", units,
                                            "Length unit of " + what + ":")
      ->capture_default_str();
}

core::OutputUnits parseUnits(const std::string& units) {
  return core::parseChoice<core::OutputUnits>(units, "--units");
}

core::OutputUnits takeUnits(core::OutputUnits units, const std::string& path) {
  return core::io::takeUnits(units, path, "'" + path + "'");
}

double unitsScale(core::OutputUnits units, const core::Skeleton& skeleton) {
  const core::LengthUnit& file = skeleton.lengthUnit();
  if (units != core::OutputUnits::File && !file.known)
    fmt::print(stderr, "trajex: note: the file does not state its length unit; using {}\n",
               file.description);
  return core::lengthScale(units, file);
}

}  // namespace trajex::cli
