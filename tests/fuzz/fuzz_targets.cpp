#include "fuzz_targets.h"

#include <string_view>

#include "trajex/core/error.h"
#include "trajex/core/io/asf_amc.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"

namespace trajex::fuzz {

namespace {

std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// What a parsed take goes through next in trajex: kinematics and writing it back.
void exercise(const core::Skeleton& skeleton, const core::Motion& motion) {
  const core::WorldMotion world = core::forwardKinematics(skeleton, motion, {.rotations = true});
  (void)core::endSitePositions(skeleton, motion, world);
  core::io::Take take{skeleton, motion, core::io::Format::Bvh, "fuzz", "fuzz"};
  const core::io::Take bvh = core::io::toBvh(take);
  const std::string text = core::io::formatBvh(bvh.skeleton, bvh.motion);
  try {
    (void)core::io::parseBvh(text, "fuzz-roundtrip.bvh");
  } catch (const core::InputError&) {
    // Values that overflow to infinity in the conversion are rejected on reading; that is fine.
  }
}

// A small CMU-like skeleton for the AMC target.
constexpr const char* kSkeleton = R"(:version 1.10
:units
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     name lowerback
     direction 0 1 0
     length 2
     axis 0 0 0 XYZ
    dof rx ry rz
  end
  begin
     name head
     direction 0 1 0
     length 1
     axis 0 0 20 XYZ
    dof rz rx l
  end
  begin
     name lhipjoint
     direction 1 -1 0
     length 1
     axis 0 0 0 XYZ
  end
:hierarchy
  begin
    root lowerback lhipjoint
    lowerback head
  end
)";

}  // namespace

int fuzzBvh(const std::uint8_t* data, std::size_t size) {
  try {
    const core::io::Take take = core::io::parseBvh(asText(data, size), "fuzz.bvh");
    exercise(take.skeleton, take.motion);
  } catch (const core::InputError&) {
  }
  return 0;
}

int fuzzAsf(const std::uint8_t* data, std::size_t size) {
  try {
    const core::Skeleton skeleton = core::io::parseAsf(asText(data, size), "fuzz.asf");
    const core::Motion rest = core::Motion::fromChannels(
        skeleton, 1.0 / 120, core::ChannelMatrix::Zero(2, skeleton.channelCount()));
    exercise(skeleton, rest);
  } catch (const core::InputError&) {
  }
  return 0;
}

int fuzzAmc(const std::uint8_t* data, std::size_t size) {
  static const core::Skeleton skeleton = core::io::parseAsf(kSkeleton, "fuzz-skeleton.asf");
  try {
    const core::Motion motion = core::io::parseAmc(asText(data, size), "fuzz.amc", skeleton);
    exercise(skeleton, motion);
  } catch (const core::InputError&) {
  }
  return 0;
}

}  // namespace trajex::fuzz
