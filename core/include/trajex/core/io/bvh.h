#pragma once

// BVH (Biovision Hierarchy) reading and writing.
//
// Reading accepts any rotation order per joint, translation channels on any joint (their values
// *replace* the matching offset components, so files that carry both, such as the Bandai Namco
// set with 6 channels on every joint, do not get doubled bones), several ROOTs, End Sites,
// tabs or spaces, CRLF/LF/mixed line endings. One frame per line. Problems raise InputError
// with the file, the line and what was expected.

#include <string>
#include <string_view>

#include "trajex/core/io/take.h"

namespace trajex::core::io {

// True when the text starts (after white space) with the HIERARCHY keyword.
bool looksLikeBvh(std::string_view head);

Take readBvh(const std::string& path, Decoding decoding = Decoding::Full);
// Parses BVH text held in memory; `name` is used in error messages.
Take parseBvh(std::string_view text, const std::string& name, Decoding decoding = Decoding::Full);

struct BvhWriteOptions {
  int precision = 0;  // significant digits; 0 = shortest text that reads back exactly
  // Multiplies every length written: offsets, end sites and every translation channel (the
  // root's and any other joint's); rotations are unchanged. See core/output_units.h.
  double lengthScale = 1.0;
};

// Writes a BVH-compatible skeleton and its motion (see toBvh for other skeletons). The file is
// written to a temporary file next to `path` and renamed, so a failure leaves nothing behind.
void writeBvh(const std::string& path, const Skeleton& skeleton, const Motion& motion,
              const BvhWriteOptions& options = {});
std::string formatBvh(const Skeleton& skeleton, const Motion& motion,
                      const BvhWriteOptions& options = {});

// The same take on a BVH-compatible skeleton with identical world joint positions: joints keep
// their names and offsets; the root gets Xposition Yposition Zposition and every joint
// Zrotation Yrotation Xrotation (the CMU/cgspeed layout); joints whose translation is animated
// (ASF `l` or translation dofs) get position channels. A BVH-compatible take is returned as is.
Take toBvh(const Take& take);

}  // namespace trajex::core::io
