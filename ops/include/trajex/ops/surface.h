#pragma once

// Surface exaggeration of a take (core/surface_filter.h): its body skinned on every frame, the
// take's filter applied to the surface's vertex trajectories, every frame's volume and facing
// checked. `trajex exaggerate --surface` and the offscreen renders (`render --surface`) run
// this. The body is built by the caller (trajex::body, which needs VTK).

#include <optional>
#include <string>

#include "trajex/core/body.h"
#include "trajex/core/io/take.h"
#include "trajex/core/surface_filter.h"
#include "trajex/ops/filter.h"

namespace trajex::ops {

struct SurfaceRequest {
  // The filter (mode, σ, amount, boundary); with a range, only those frames, as a clip.
  FilterRequest filter;
  bool keepVolume = false;
  core::Skinning skinning = core::Skinning::DualQuaternion;
};

struct SurfaceReport {
  std::string file;
  double metresPerUnit = 1;  // of the body (the take's skeleton)
  int firstFrame = 0;        // the take's frame of the sequence's frame 0
  int frames = 0, vertices = 0, triangles = 0;
  FilterReport filter;
  core::Skinning skinning = core::Skinning::DualQuaternion;
  bool keepVolume = false;
  core::SurfaceFilterReport perFrame;  // volumes in the body's unit cubed
};

struct SurfaceResult {
  core::SurfaceSequence surface;  // in the body's unit
  SurfaceReport report;
};

// `positions` are the take's own (ops::positions); `body` is built on the take's skeleton.
// InputErrors name --sigma, --amount, --frames, or the memory the surface would need.
SurfaceResult exaggerateSurface(const core::io::Take& take, const core::Trajectories& positions,
                                const core::BodyMesh& body, const SurfaceRequest& request);

}  // namespace trajex::ops
