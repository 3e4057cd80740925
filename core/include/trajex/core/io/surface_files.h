#pragma once

// A body's surface over time and its triangles, for the programs that play vertex animation:
// - Point Cache 2 (.pc2), the point-cache format of 3ds Max that Blender's Mesh Cache modifier
//   and Houdini read: the 12 bytes "POINTCACHE2\0", then little-endian int32 version (1), int32
//   vertex count, float32 start frame, float32 sampling (frames between samples, 1), int32
//   sample count, then every sample's vertices as float32 x, y, z;
// - a NumPy array (.npy): frames × vertices × 3 float32 in C order, read with numpy.load;
// - Wavefront OBJ (.obj): the triangles over one frame's vertices ("v x y z", then "f a b c",
//   1-based), the vertices in the sequence's order, so that a reader which keeps them (Blender's
//   importer does unless told to split) can play the cache on the mesh.
// All in metres (`scale` takes the body's unit to them), Y up as the takes are.

#include <array>
#include <span>
#include <string>

#include "trajex/core/surface_filter.h"

namespace trajex::core::io {

// Writes `surface` to `path` as the writer its extension names (.pc2 or .npy). The first
// sample is frame `firstFrame` of the take (a Point Cache stores it).
void writeSurface(const std::string& path, const SurfaceSequence& surface, double scale,
                  int firstFrame);

// The mesh with the vertices of `surface`'s frame `frame`.
void writeSurfaceMesh(const std::string& path, std::span<const std::array<int, 3>> triangles,
                      const SurfaceSequence& surface, int frame, double scale);

}  // namespace trajex::core::io
