#pragma once

// Writing takes in the format the output's extension names: the writers of OutputKind::Take in
// formats.h (.bvh, .glb, .gltf). Outputs are checked with writerFor (ops::checkOutputs) before
// any work; these only dispatch.

#include <span>
#include <string>

#include "trajex/core/io/gltf.h"
#include "trajex/core/motion.h"
#include "trajex/core/output_units.h"
#include "trajex/core/skeleton.h"

namespace trajex::core::io {

// One take: glTF for .glb and .gltf, BVH otherwise. BVH: a skeleton that is not BVH-compatible
// (ASF) is written in the CMU layout (toBvh). glTF: one figure, named, like its animation, after
// the file's stem. BVH lengths are multiplied by `bvhLengthScale` (--units, see
// core/output_units.h); glTF is in metres whatever the take's unit, as the standard says.
void writeTake(const std::string& path, const Skeleton& skeleton, const Motion& motion,
               double bvhLengthScale = 1.0);

// True when `path` names a take format that holds several characters in one file (glTF).
bool holdsSeveralTakes(const std::string& path);

// The unit a take written to `path` is in: a glTF file is in metres, as the glTF standard says,
// so there `units` may be only file or m (InputError on --units otherwise, `named` saying which
// output: "'x.glb'" or "--take-format glb"); a BVH is in `units`.
OutputUnits takeUnits(OutputUnits units, const std::string& path, const std::string& named);

// Several characters in one file (glTF only: holdsSeveralTakes), the animation named `name`.
void writeTakes(const std::string& path, std::span<const GltfCharacter> characters,
                const std::string& name);

}  // namespace trajex::core::io
