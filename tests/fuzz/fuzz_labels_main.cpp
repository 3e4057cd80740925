// libFuzzer entry point for the label CSV reader.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return trajex::fuzz::fuzzLabels(data, size);
}
