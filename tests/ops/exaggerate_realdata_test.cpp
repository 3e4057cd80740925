// The exaggeration operation every front end runs, on real takes: what the user gets after IK.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "motion_checks.h"
#include "test_data.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/load.h"

namespace trajex::ops {
namespace {

using test::p99VelocityChange;
using test::velocityChange;

// The 02_05 punch stretched by K over frames 300–420, after IK, as `trajex exaggerate` writes
// it: the end point within 1 mm, every frame before the range and after the 0.3 s return the
// input's to 1e-6, and at the seams (300, 420, 456) no joint's velocity jumps by more than the
// input's own change there plus 1.5 × max(1, K) × the input's 99th-percentile change. Measured:
// at most 0.11, 0.81 and 0.49 of that bound for K = 0.5, 2 and 3. (K = 5 reaches 6.5 × at the
// end frame, where the end point pulls the body after an arm that cannot reach it.) With planted
// feet held the same holds: the feet are held only over the frames the edit moves, so a contact
// elsewhere is left as recorded, not pinned to its mean.
TEST(ExaggerateRealData, StretchedPunchAfterIkIsLocalSmoothAndMeetsItsEndPoint) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  LoadRequest punch;
  punch.file = dir + "/asf-amc/02/02_05.amc";
  const core::io::Take take = load(punch);
  const core::Trajectories input = positions(take);
  const core::FrameRange range{300, 420};
  const int blendEnd = range.last + 36;
  for (const auto& [k, keepFeet] :
       {std::pair{0.5, false}, std::pair{2.0, false}, std::pair{3.0, false}, std::pair{2.0, true},
        std::pair{3.0, true}}) {
    SCOPED_TRACE(testing::Message() << "K " << k << (keepFeet ? ", feet held" : ""));
    ExaggerateRequest request;
    request.keepFeet = keepFeet;
    FitRequest fit;
    fit.stretch = k;
    fit.joints = {"rwrist"};
    fit.ranges = {range};
    request.fit = fit;
    const ExaggerateResult r = exaggerate(take, input, request);
    ASSERT_EQ(r.report.ik.endPoints.size(), 1u);
    EXPECT_TRUE(r.report.ik.endPoints[0].reached);
    EXPECT_LE(r.report.ik.endPoints[0].errorMetres, 1e-3);
    const core::Trajectories& out = r.positions;
    for (int j = 0; j < out.jointCount(); ++j) {
      SCOPED_TRACE(take.skeleton.name(j));
      double outside = 0;
      for (int f = 0; f < out.frameCount(); ++f)
        if (f < range.first || f >= blendEnd)
          outside = std::max(outside, (out.position(j, f) - input.position(j, f)).norm());
      EXPECT_LT(outside, 1e-6);
      const double bound = 1.5 * std::max(1.0, k) * p99VelocityChange(input, j);
      for (const int seam : {range.first, range.last, blendEnd})
        EXPECT_LE(velocityChange(out, j, seam), velocityChange(input, j, seam) + bound)
            << "frame " << seam;
    }
  }
}

}  // namespace
}  // namespace trajex::ops
