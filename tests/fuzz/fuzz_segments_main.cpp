// libFuzzer entry point for the segments CSV reader.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return trajex::fuzz::fuzzSegments(data, size);
}
