#pragma once

// Fuzz entry points for the readers. Each parses arbitrary bytes; an InputError is the expected
// answer to bad input, anything else (a crash, a sanitizer report, another exception) is a bug.

#include <cstddef>
#include <cstdint>

namespace trajex::fuzz {

int fuzzBvh(const std::uint8_t* data, std::size_t size);
int fuzzAsf(const std::uint8_t* data, std::size_t size);
int fuzzAmc(const std::uint8_t* data, std::size_t size);

}  // namespace trajex::fuzz
