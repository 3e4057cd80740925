// libFuzzer entry point for the end-point targets reader.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return trajex::fuzz::fuzzTargets(data, size);
}
