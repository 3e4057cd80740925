// libFuzzer entry point for the trajex option parser.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return trajex::fuzz::fuzzCli(data, size);
}
