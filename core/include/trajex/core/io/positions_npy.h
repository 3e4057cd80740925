#pragma once

// Joint trajectories as a NumPy array file (NPY format 1.0): frames × joints × 3 float64 in C
// order ('<f8', 'fortran_order': False), read with numpy.load. Frame f is row f (0-based); the
// joints are in skeleton order, their names one per line in a text file beside it
// (jointNamesPathFor). The header is exactly NumPy's: the magic "\x93NUMPY", version 1.0, its
// length as little-endian uint16, then the dict padded with spaces and ended by '\n' so the
// array data starts at a multiple of 64 bytes.

#include <string>
#include <vector>

#include "trajex/core/trajectories.h"

namespace trajex::core::io {

struct PositionsNpyOptions {
  double scale = 1.0;  // multiplies x, y, z (e.g. metres per file unit)
};

// The header (magic to newline) of a little-endian array of `shape` in C order: float64 ("<f8"),
// or the NumPy type `descr` names ("<f4": float32).
std::string npyHeader(const std::vector<long long>& shape, const std::string& descr = "<f8");

// The whole file: header and data in one buffer.
std::string formatPositionsNpy(const Trajectories& positions,
                               const PositionsNpyOptions& options = {});

// OUT.npy → OUT.joints.txt (any other name gets ".joints.txt" appended).
std::string jointNamesPathFor(const std::string& npyPath);
// One joint name per line, each ended by '\n'. Names never hold a line break (the readers
// split names on white space); one that did would be refused with std::logic_error.
std::string formatJointNames(const std::vector<std::string>& jointNames);

// Writes the array to `npyPath` and the names to jointNamesPathFor(npyPath), each through a
// temporary file renamed into place. The names are written last, after the array is whole.
void writePositionsNpy(const std::string& npyPath, const std::vector<std::string>& jointNames,
                       const Trajectories& positions, const PositionsNpyOptions& options = {});

}  // namespace trajex::core::io
