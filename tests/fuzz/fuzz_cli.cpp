// Fuzz entry point for the trajex command line: arbitrary arguments parsed into the program's
// own app (cli::makeApp). Only parsing runs, never an action: actions read and write the paths
// they are given, and a fuzzer must open no file (the parse itself at most looks a path up, for
// CLI11's ExistingFile check). The value parsers of trajex::ops, which the actions call before
// any file work, run on every argument instead.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app.h"
#include "fuzz_targets.h"
#include "trajex/core/error.h"
#include "trajex/ops/options.h"

namespace trajex::fuzz {

namespace {

std::vector<std::string> splitArguments(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> out;
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n' || c == '\0') {
      out.push_back(std::move(current));
      current.clear();
    } else {
      current += c;
    }
  }
  out.push_back(std::move(current));
  return out;
}

bool namesSubcommand(const CLI::App& app, const std::string& arg) {
  for (const CLI::App* command : app.get_subcommands({}))
    if (command->check_name(arg)) return true;
  return false;
}

template <class F>
void expectInputErrorOrValue(F parse) {
  try {
    (void)parse();
  } catch (const core::InputError&) {
  }
}

// Every argument (and the value after '=' in --option=value) through the value parsers.
void parseValues(const std::vector<std::string>& args) {
  for (const std::string& arg : args) {
    std::vector<std::string> texts{arg};
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos)
      texts.push_back(arg.substr(eq + 1));
    for (const std::string& text : texts) {
      expectInputErrorOrValue([&] { return ops::parseSigma(text, "--sigma"); });
      expectInputErrorOrValue([&] { return ops::parseSeconds(text, "--min-length"); });
      expectInputErrorOrValue([&] { return ops::parseFrameRanges(text, "--frames"); });
      expectInputErrorOrValue([&] { return ops::parseTarget(text, "--target"); });
      expectInputErrorOrValue([&] { return ops::splitList(text); });
    }
  }
}

}  // namespace

int fuzzCli(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // A fresh app for every input: a parse leaves values in the option variables, and an input
  // must not depend on the ones before it.
  const cli::CommandLine cli = cli::makeApp();
  CLI::App& app = *cli.app;
  // Arguments that start with no subcommand get one, picked by the first byte (which stays
  // part of the first argument, so that seeds are plain argument lists).
  std::vector<std::string> args = splitArguments(data, size);
  if (args.front().rfind('-', 0) != 0 && !namesSubcommand(app, args.front())) {
    const std::vector<CLI::App*> commands = app.get_subcommands({});
    args.insert(args.begin(), commands[data[0] % commands.size()]->get_name());
  }
  std::vector<const char*> argv{"trajex"};
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  // Only CLI::ParseError: the program catches nothing else around its parse.
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
  }
  parseValues(args);
  return 0;
}

}  // namespace trajex::fuzz
