#pragma once

// What trajex accepts, the same for every format and front end. A take or option outside these
// is refused with an InputError before any work is done, so no input can make trajex run for
// hours, exhaust memory, overflow the stack or write NaN. The README lists them for users.

#include <cstddef>
#include <string>

namespace trajex::core {

// Skeletons: the largest capture rigs (hand and face markers included) have a few hundred
// joints; chains in real rigs are under 50 deep.
inline constexpr int kMaxJoints = 10'000;
inline constexpr int kMaxDepth = 512;  // joints from a root to its deepest descendant

// Takes: ten million frames is a day at 120 fps.
inline constexpr long long kMaxFrames = 10'000'000;
// Frame times from a microsecond (1 MHz capture) to an hour.
inline constexpr double kMinFrameTime = 1e-6;
inline constexpr double kMaxFrameTime = 3600;

// Every length and angle a file gives, in its own units. Real takes stay below 1e5 (a
// kilometre in millimetres); the bound leaves room for any unit while keeping every product
// the filters and the IK form (a value times 1/σ² or times the frame rate squared) finite.
inline constexpr double kMaxFileValue = 1e9;
inline constexpr const char* kMaxFileValueText = "1e9";

// Working memory of one command. Estimated from the take's size before the work starts; a
// command that would need more is refused. TRAJEX_MEMORY_BUDGET (bytes, or with a K/M/G suffix)
// sets it; the default is 4 GiB.
inline constexpr std::size_t kDefaultMemoryBudget = std::size_t{4} << 30;
std::size_t memoryBudget();
// Throws InputError naming `what` when `bytes` exceed the budget.
void checkMemory(double bytes, const std::string& what);

}  // namespace trajex::core
