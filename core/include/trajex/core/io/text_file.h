#pragma once

// Reading a file trajex was given whole: only a regular file (a FIFO would hang, /dev/zero never
// end, a folder is a mistake) and only up to a size, so work and memory stay bounded on any
// input. Takes may be large; the small files beside them (scenes, targets, joint maps, labels,
// segments, manifests) are held to a much smaller limit.

#include <cstddef>
#include <string>

namespace trajex::core::io {

inline constexpr std::size_t kMaxTakeBytes = std::size_t{2} << 30;      // 2 GiB
inline constexpr std::size_t kMaxSidecarBytes = std::size_t{64} << 20;  // 64 MiB

// The file's bytes; an InputError naming the file when it is not a regular file, cannot be read
// or is larger than `limit` (`what` names it in the message: "a scene file").
std::string readTextFile(const std::string& path, std::size_t limit, const std::string& what);

}  // namespace trajex::core::io
