#pragma once

// Surface exaggeration, the exaggeration paper's next step: the trajectory filters applied to the
// trajectories of a body's surface vertices instead of its joints, so that the body itself
// squashes and stretches (a fist swells ahead of a punch, a belly lags behind a jump) while the
// skeleton under it moves as captured.
//
// The body is skinned on every frame of the take (body.h); each vertex coordinate is then
// filtered over time exactly as a joint coordinate is (filter_modes.h: the same kernels, σ and
// boundary). Every frame of the result is checked against the skinned surface of the same frame:
// the volume it encloses, and each triangle's facing (a triangle whose normal turns against the
// skinned one's, or that collapses, has flipped: the surface passed through itself there).
//
// Keeping the volume: a filter changes the enclosed volume (a stretch adds some, a squash takes
// some away). With keepVolume every frame's surface is moved along its vertex normals by the one
// distance δ that restores the skinned surface's volume on that frame: V(δ), a cubic in δ, is
// solved by Newton's method from δ = ΔV / area (the first-order step), to 1e-7 of the volume
// (float vertices metres from the origin hold it to about 1e-5). A uniform normal offset keeps the
// filtered shape (its squash and stretch) and changes every part of the body by the same
// thickness, a millimetre or two for the exaggerations users choose.

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "trajex/core/body.h"
#include "trajex/core/filter_modes.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

// A surface over time: the vertices of every frame, frame by frame (frame f's vertices are
// positions[f · vertexCount, (f + 1) · vertexCount)).
struct SurfaceSequence {
  int frameCount = 0;
  int vertexCount = 0;
  std::vector<Eigen::Vector3f> positions;

  std::span<const Eigen::Vector3f> frame(int f) const {
    return std::span(positions).subspan(static_cast<std::size_t>(f) * vertexCount, vertexCount);
  }
  std::span<Eigen::Vector3f> frame(int f) {
    return std::span(positions).subspan(static_cast<std::size_t>(f) * vertexCount, vertexCount);
  }
};

// The memory a surface exaggeration of `vertices` over `frames` needs: the skinned and the
// filtered sequence and a chunk of vertex trajectories (in doubles, with the filter's own
// buffers) per core. For the memory check before the work (limits.h).
double surfaceFilterBytes(int vertices, int frames);

// The body skinned on every frame of `positions` (posesFromPositions, then skin; `scale` takes
// the body's unit to the positions'), in the body's unit. Frames are done in parallel.
SurfaceSequence skinSequence(const BodyMesh& body, const Trajectories& positions,
                             Skinning skinning = Skinning::DualQuaternion, double scale = 1);

// Area-weighted unit vertex normals of a surface (zero where no triangle around has area).
void surfaceNormals(std::span<const std::array<int, 3>> triangles,
                    std::span<const Eigen::Vector3f> vertices, std::span<Eigen::Vector3f> normals);

// The volume a closed, outward-oriented surface encloses (divergence theorem).
double enclosedVolume(std::span<const std::array<int, 3>> triangles,
                      std::span<const Eigen::Vector3f> vertices);

// Triangles of `now` that face against the same triangle of `reference` (their normals' dot
// product is not positive: turned over, or collapsed to a line); triangles collapsed in the
// reference are not counted.
int flippedTriangles(std::span<const std::array<int, 3>> triangles,
                     std::span<const Eigen::Vector3f> reference,
                     std::span<const Eigen::Vector3f> now);

// Per frame of a surface exaggeration, what the report gives.
struct SurfaceFilterReport {
  std::vector<double> skinnedVolume;   // the skinned surface's
  std::vector<double> filteredVolume;  // after filtering, before any correction
  std::vector<double> volume;          // of the result
  std::vector<double> offset;          // the normal offset that kept the volume (0 without)
  std::vector<int> flipped;            // triangles flipped in the result
  // max over frames of |filtered / skinned − 1| and of |result / skinned − 1|
  double maxFilteredVolumeChange() const;
  double maxVolumeChange() const;
  long long flippedTriangleFrames() const;
  int framesWithFlips() const;
};

struct SurfaceFilterOptions {
  FilterMode mode = FilterMode::Cartoon;
  FilterParams params;
  bool keepVolume = false;
};

// The filter of `options` applied to every vertex trajectory of `skinned` (the body's skinned
// surface), then every frame checked (and, with keepVolume, its volume restored) as the header
// says. The filter runs on chunks of vertices in parallel, frames are checked in parallel.
SurfaceSequence filterSurface(const BodyMesh& body, const SurfaceSequence& skinned,
                              const SurfaceFilterOptions& options,
                              SurfaceFilterReport* report = nullptr);

// What every front end runs: the memory it needs checked (limits.h: an InputError naming the
// surface), then skinSequence and filterSurface.
SurfaceSequence exaggerateBodySurface(const BodyMesh& body, const Trajectories& positions,
                                      const SurfaceFilterOptions& options,
                                      Skinning skinning = Skinning::DualQuaternion,
                                      double scale = 1, SurfaceFilterReport* report = nullptr);

}  // namespace trajex::core
