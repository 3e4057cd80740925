#pragma once

// Bodies for glTF outputs (`--body`) and surface exaggeration (`exaggerate --surface`). They are
// built by trajex::body, which links VTK and so is part of trajex-full only: trajex hands a command
// with --body to it (full_program.h), and trajex-full's app registers the builder here.

#include <functional>
#include <string>

#include "trajex/core/body.h"
#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"

namespace trajex::cli {

using BodyBuilder =
    std::function<core::BodyMesh(const core::Skeleton&, const core::Motion&, double ageYears)>;
void setBodyBuilder(BodyBuilder builder);

// The body of a take's skeleton (ageYears 0: an adult), posed as its first frame places the
// joints. InputError naming `option` (the one that asked for a body) when this program cannot
// build bodies.
core::BodyMesh buildBody(const core::Skeleton& skeleton, const core::Motion& motion,
                         double ageYears, const std::string& option = "--body");

}  // namespace trajex::cli
