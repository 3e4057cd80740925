// libFuzzer entry point for the scene reader and writer.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return trajex::fuzz::fuzzScene(data, size);
}
