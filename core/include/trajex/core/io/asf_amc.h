#pragma once

// Acclaim ASF (skeleton) and AMC (motion) reading, as used by the CMU motion capture database.
//
// Conventions, following the Acclaim format and the CMU viewer:
// - `:units length L`: lengths are inches × L (CMU writes 0.45), so metres = value / L × 0.0254.
//   `angle deg|rad` sets the unit of `axis`, `orientation`, `limits` and the AMC values (an AMC
//   `:RADIANS` or `:DEGREES` line overrides it for the motion).
// - A bone's `axis a b c ORD` is its local frame C: the rotations about the axes of ORD, applied
//   in that order with the values in that order (XYZ: C = Rz(c)·Ry(b)·Rx(a)).
// - `dof` lists the AMC values of the bone in file order; rotations are applied in that order
//   too (rx ry rz: M = Rz·Ry·Rx). The bone's rotation relative to its parent is C·M·C⁻¹.
// - A trajex joint sits at the start of its bone: the root, then each bone's start, which is its
//   parent bone's end (parent direction × length). Leaf bones end in an end site.
// - `l` lengthens the bone along its direction; tx/ty/tz translate the bone start through C.
// - The root's `order` gives the AMC root values; its `axis` gives the order in which the root
//   rotations are applied; `position` is its rest offset and `orientation` its C.
// AMC files carry no frame rate; CMU captured at 120 fps, the default.

#include <string>
#include <string_view>

#include "trajex/core/io/formats.h"
#include "trajex/core/io/take.h"

namespace trajex::core::io {

bool looksLikeAsf(std::string_view head);
bool looksLikeAmc(std::string_view head);

Skeleton readAsf(const std::string& path);
Skeleton parseAsf(std::string_view text, const std::string& name);

Motion parseAmc(std::string_view text, const std::string& name, const Skeleton& skeleton,
                double fps = kCmuFrameRate, Decoding decoding = Decoding::Full);
Take readAsfAmc(const std::string& asfPath, const std::string& amcPath, double fps = kCmuFrameRate,
                Decoding decoding = Decoding::Full);

}  // namespace trajex::core::io
