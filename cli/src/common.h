#pragma once

// Pieces every trajex subcommand shares: loading a take from the usual options, output checks
// and exit codes.

#include <CLI/CLI.hpp>
#include <string>

#include "trajex/core/io/reader.h"

namespace trajex::cli {

// Exit codes: 0 success, 1 an unexpected failure, 2 bad input (file, option, target).
inline constexpr int kExitInputError = 2;

struct TakeOptions {
  std::string file;
  std::string skeleton;
  double fps = core::io::kCmuFrameRate;
};

// Adds FILE, --skeleton and --fps to a subcommand.
void addTakeOptions(CLI::App& command, TakeOptions& options);
core::io::Take loadTake(const TakeOptions& options);

// Throws InputError when `output` is one of the input files (writes never clobber the input).
void checkOutputIsNotInput(const std::string& output, const core::io::Take& take);

}  // namespace trajex::cli
