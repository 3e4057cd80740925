#pragma once

// The trajex command line as one CLI11 app: every subcommand with its options and the action
// that runs it. The program parses its arguments into it; the option-parser fuzz target parses
// arbitrary arguments into the same app, so both see the same options and checks.

#include <CLI/CLI.hpp>
#include <memory>
#include <utility>
#include <vector>

#include "commands.h"

namespace trajex::cli {

struct CommandLine {
  // Held by pointer: a CLI::App cannot be moved, and the actions refer to its subcommands.
  std::unique_ptr<CLI::App> app;
  std::vector<std::pair<CLI::App*, Action>> actions;

  // The action of the subcommand the last parse chose; nullptr before a parse.
  const Action* chosen() const;
};

CommandLine makeApp();

}  // namespace trajex::cli
