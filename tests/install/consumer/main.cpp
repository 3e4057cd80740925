// Uses the installed trajex libraries: reads a take, computes its joint positions and prints
// what install_test.cmake compares with `trajex info`, the file's SHA-256 and `trajex segment`.
// Built once with CMake (every installed library) and once with pkg-config (core only).

#include <cstdio>
#include <exception>

#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/version.h"
#ifdef TRAJEX_CONSUMER_SEGMENTATION
#include "trajex/segmentation/segment_take.h"
#endif
#ifdef TRAJEX_CONSUMER_OPS
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/load.h"
#endif
#ifdef TRAJEX_CONSUMER_BATCH
#include "trajex/batch/batch.h"
#endif
#ifdef TRAJEX_CONSUMER_VIS
#include "trajex/vis/palette.h"
#endif

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: trajex_consumer TAKE.bvh\n");
    return 2;
  }
  try {
    const auto take = trajex::core::io::readTake(argv[1]);
    const auto positions = trajex::core::jointPositions(take.skeleton, take.motion);
    std::printf("trajex %s\n", trajex::kVersion);
    std::printf("joints %d\n", positions.jointCount());
    std::printf("frames %d\n", positions.frameCount());
#ifdef TRAJEX_CONSUMER_SEGMENTATION
    const auto segments =
        trajex::segmentation::segmentTake(take.skeleton, take.motion, positions, {});
    std::printf("cuts %zu\n", segments.cuts.size());
#endif
#ifdef TRAJEX_CONSUMER_OPS
    // The operations layer: a cartoon exaggeration put back together by IK.
    trajex::ops::ExaggerateRequest request;
    request.filter = trajex::ops::FilterRequest{};
    request.threads = 1;
    const auto exaggerated =
        trajex::ops::exaggerate(trajex::ops::load({argv[1]}), positions, request);
    std::printf("exaggerated frames %d\n", exaggerated.motion.frameCount());
#endif
#ifdef TRAJEX_CONSUMER_BATCH
    std::printf("sha256 %s\n", trajex::batch::fileSha256(argv[1]).c_str());
#endif
#ifdef TRAJEX_CONSUMER_VIS
    const auto color = trajex::vis::characterColor(0);
    std::printf("vis %.2f %.2f %.2f\n", color[0], color[1], color[2]);
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trajex_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
