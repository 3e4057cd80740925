#include "trajex/core/io/take_writer.h"

#include <filesystem>
#include <stdexcept>

#include "trajex/core/error.h"
#include "trajex/core/io/bvh.h"

namespace trajex::core::io {

void writeTake(const std::string& path, const Skeleton& skeleton, const Motion& motion,
               double bvhLengthScale) {
  if (holdsSeveralTakes(path)) {
    const GltfCharacter character{std::filesystem::path(path).stem().string(), &skeleton, &motion};
    writeTakes(path, {&character, 1}, character.name);
    return;
  }
  // Everything else is BVH, as before glTF existed: a character device such as /dev/null has
  // no extension and is written through.
  if (skeleton.isBvhCompatible()) {
    writeBvh(path, skeleton, motion, {.lengthScale = bvhLengthScale});
    return;
  }
  Take take;
  take.skeleton = skeleton;
  take.motion = motion;
  const Take bvh = toBvh(take);
  writeBvh(path, bvh.skeleton, bvh.motion, {.lengthScale = bvhLengthScale});
}

bool holdsSeveralTakes(const std::string& path) {
  return gltfContainerFor(path).has_value();
}

OutputUnits takeUnits(OutputUnits units, const std::string& path, const std::string& named) {
  if (!holdsSeveralTakes(path)) return units;
  if (units == OutputUnits::Centimetres)
    throw InputError("--units", 0,
                     named +
                         " is glTF, which is in metres as the glTF standard says; --units cm is "
                         "for BVH and CSV outputs");
  return OutputUnits::Metres;
}

void writeTakes(const std::string& path, std::span<const GltfCharacter> characters,
                const std::string& name) {
  if (!holdsSeveralTakes(path))
    throw std::logic_error("writeTakes: '" + path + "' is not a glTF output");
  writeGltf(path, {characters, name});
}

}  // namespace trajex::core::io
