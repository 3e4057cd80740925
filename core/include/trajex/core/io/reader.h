#pragma once

// Opens a take in any registered format (formats.h): BVH, or an AMC motion with its ASF skeleton.

#include <string>

#include "trajex/core/io/asf_amc.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/take.h"

namespace trajex::core::io {

// Picks the reader by extension, falling back to the file's first bytes.
// For an AMC without skeletonPath, the single .asf file in the AMC's folder is used; none or
// several is an InputError that names them.
Take readTake(const std::string& path, const ReadOptions& options = {});

// The ASF an AMC would be read with when no skeleton is given.
std::string findSkeletonFor(const std::string& amcPath);

}  // namespace trajex::core::io
