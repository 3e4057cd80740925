#pragma once

#include <string>

#include "trajex/core/motion.h"
#include "trajex/core/skeleton.h"

namespace trajex::core::io {

enum class Format { Bvh, AsfAmc };

// A loaded take: the skeleton, its motion and where they came from.
struct Take {
  Skeleton skeleton;
  Motion motion;
  Format format = Format::Bvh;
  std::string motionPath;    // the BVH or AMC file
  std::string skeletonPath;  // the ASF file (ASF/AMC), or the BVH file itself
};

}  // namespace trajex::core::io
