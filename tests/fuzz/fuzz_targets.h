#pragma once

// Fuzz entry points for the readers and the command line. Each parses arbitrary bytes; an
// InputError (or, for the command line, a CLI::ParseError) is the expected answer to bad input,
// anything else (a crash, a sanitizer report, another exception) is a bug.

#include <cstddef>
#include <cstdint>

namespace trajex::fuzz {

int fuzzBvh(const std::uint8_t* data, std::size_t size);
int fuzzAsf(const std::uint8_t* data, std::size_t size);
int fuzzAmc(const std::uint8_t* data, std::size_t size);
// Sidecar files: a scene (read, written and read back), an end-point targets file (and each of
// its lines as a --target value), a label CSV and trajex's own segments CSV.
int fuzzScene(const std::uint8_t* data, std::size_t size);
int fuzzTargets(const std::uint8_t* data, std::size_t size);
int fuzzLabels(const std::uint8_t* data, std::size_t size);
int fuzzSegments(const std::uint8_t* data, std::size_t size);
#ifdef TRAJEX_FUZZ_HAS_CLI
// The trajex command line: the input is its arguments, one per line (or NUL-separated), and
// the first byte picks a subcommand to put first when the arguments start with none.
int fuzzCli(const std::uint8_t* data, std::size_t size);
#endif

}  // namespace trajex::fuzz
