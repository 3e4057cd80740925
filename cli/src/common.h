#pragma once

// Pieces every trajex subcommand shares: the take options, choices read from their name tables,
// and exit codes. Subcommands parse options into ops requests, call the operation and format
// its result; nothing else.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/output_units.h"
#include "trajex/ops/load.h"
#include "trajex/ops/request_args.h"

namespace trajex::cli {

// Exit codes: 0 success, 1 a failure trajex did not expect (a bug) or a comparison that failed,
// 2 anything the user can fix: a bad file, option, field or value.
inline constexpr int kExitInputError = 2;

// A number check for options: finite and within [lo, hi]. Unlike CLI::Range and
// CLI::PositiveNumber it refuses "nan" (which compares false with every bound) and "inf", so
// no option can silently take its default or carry NaN into the work.
CLI::Validator numberFrom(double lo, double hi);
// The same for bounds the operations check too (trajex/ops/request_args.h).
inline CLI::Validator numberFrom(ops::Bounds bounds) {
  return numberFrom(bounds.lo, bounds.hi);
}
// Any finite number (for options whose range depends on the take, checked by the operation).
CLI::Validator finiteNumber();
// A finite number above zero, or from zero.
CLI::Validator positiveNumber();
CLI::Validator nonNegativeNumber();

// Adds FILE, --skeleton and --fps to a subcommand.
void addTakeOptions(CLI::App& command, ops::LoadRequest& take);

// An option whose value is one of the names in E's table; the help lists them with their help.
template <class E>
CLI::Option* addChoiceOption(CLI::App& command, const std::string& name, std::string& value,
                             const std::string& help) {
  return command.add_option(name, value, help + "\n" + core::choiceHelp<E>("    "))
      ->check(CLI::IsMember(core::choiceNames<E>()));
}

// --units file|m|cm, for every command that writes lengths (BVH, positions): `what` names
// what is written in them.
CLI::Option* addUnitsOption(CLI::App& command, std::string& units, const std::string& what);
core::OutputUnits parseUnits(const std::string& units);
// What --units scales in a take's output, for its help.
inline constexpr const char* kTakeUnitsWhat =
    "a BVH output's offsets and translations (a glTF file is in metres)";
// The unit a take written to `path` is in (core::io::takeUnits): metres for glTF.
core::OutputUnits takeUnits(core::OutputUnits units, const std::string& path);
// The factor that turns `skeleton`'s lengths into `units`. A note on stderr says so when metres
// or centimetres are asked of a take whose own unit was only guessed.
double unitsScale(core::OutputUnits units, const core::Skeleton& skeleton);

// An output path with the option that names it, for ops::checkOutputs.
inline ops::Output output(const std::string& path, core::io::OutputKind kind,
                          const std::string& option) {
  return {path, kind, option};
}

}  // namespace trajex::cli
