#include "bodies.h"

#include <utility>

#include "trajex/core/error.h"

namespace trajex::cli {

namespace {
BodyBuilder& registered() {
  static BodyBuilder builder;
  return builder;
}
}  // namespace

void setBodyBuilder(BodyBuilder builder) {
  registered() = std::move(builder);
}

core::BodyMesh buildBody(const core::Skeleton& skeleton, const core::Motion& motion,
                         double ageYears, const std::string& option) {
  if (!registered())
    throw core::InputError(option, 0,
                           "bodies are built by trajex-full (trajex with rendering), which is not "
                           "part of this build");
  return registered()(skeleton, motion, ageYears);
}

}  // namespace trajex::cli
