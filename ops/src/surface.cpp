#include "trajex/ops/surface.h"

#include "trajex/core/error.h"
#include "trajex/ops/options.h"

namespace trajex::ops {

SurfaceResult exaggerateSurface(const core::io::Take& take, const core::Trajectories& positions,
                                const core::BodyMesh& body, const SurfaceRequest& request) {
  int first = 0, count = take.motion.frameCount();
  if (request.filter.range) {
    checkFrameRanges({*request.filter.range}, take.motion.frameCount(), "--frames");
    first = request.filter.range->first;
    count = request.filter.range->count();
  }
  core::SurfaceFilterOptions options;
  options.mode = request.filter.mode;
  options.params = filterParams(take, count, request.filter);
  options.keepVolume = request.keepVolume;
  core::Trajectories clip = core::Trajectories::uninitialized(positions.jointCount(), count);
  clip.data() = positions.data().middleRows(first, count);
  SurfaceResult out;
  SurfaceReport& r = out.report;
  out.surface = core::exaggerateBodySurface(body, clip, options, request.skinning, 1, &r.perFrame);
  for (const Eigen::Vector3f& p : out.surface.positions)
    if (!p.allFinite())
      throw core::InputError(take.motionPath, 0, "the filtered surface is not finite");
  r.file = take.motionPath;
  r.metresPerUnit = take.skeleton.lengthUnit().metresPerUnit;
  r.firstFrame = first;
  r.frames = count;
  r.vertices = body.vertexCount();
  r.triangles = body.triangleCount();
  r.filter = describeFilter(request.filter, options.params);
  r.skinning = request.skinning;
  r.keepVolume = request.keepVolume;
  return out;
}

}  // namespace trajex::ops
