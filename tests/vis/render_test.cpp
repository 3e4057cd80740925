// Render tests of trajex::vis: each renders offscreen at a fixed size with the automatic camera
// and checks the image is not blank and that known features (joints, ghosts, bands) have their
// colours where they project. The comparisons with the baseline PNGs in data/baselines are one
// line each in tests/CMakeLists.txt (trajex_render_test, through `trajex render|plot --compare`).

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <cstdlib>

#include "test_data.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/trajectory_filter.h"
#include "trajex/segmentation/segmentation.h"
#include "trajex/vis/chart_view.h"
#include "trajex/vis/display.h"
#include "trajex/vis/image_compare.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/plots.h"
#include "trajex/vis/scene_view.h"

namespace trajex::vis {
namespace {

constexpr int kWidth = 640, kHeight = 360;

class Render : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      requireDisplay("ctest");
    } catch (const NoDisplayError& e) {
      if (std::getenv("CI")) FAIL() << e.what();
      GTEST_SKIP() << e.what();
    }
    walk = core::io::readTake(std::string(TRAJEX_PROJECT_DATA_DIR) + "/demo/walk.bvh");
    positions = core::jointPositions(walk.skeleton, walk.motion);
  }

  CharacterInput character(const core::Trajectories& p) const {
    CharacterInput c;
    c.name = "walk";
    c.parents.assign(walk.skeleton.parents().begin(), walk.skeleton.parents().end());
    for (int j = 0; j < walk.skeleton.jointCount(); ++j)
      c.jointNames.push_back(walk.skeleton.name(j));
    c.positions = p;
    return c;
  }
  int joint(const char* name) const { return walk.skeleton.find(name).value(); }

  static void expectNotBlank(vtkImageData* image) {
    EXPECT_GT(greyVariance(image), kBlankGreyVariance) << "the image is blank";
  }

  // The pixel's colour is the character's: its strongest channel is the colour's.
  static void expectColourAt(vtkImageData* image, const Eigen::Vector2d& at, const Rgb& colour,
                             const std::string& what, int contrast = 60) {
    const int x = static_cast<int>(std::lround(at.x())), y = static_cast<int>(std::lround(at.y()));
    ASSERT_TRUE(x >= 0 && y >= 0 && x < kWidth && y < kHeight) << what << " is off the image";
    // Shading darkens and brightens; the hue stays: compare channel order, nearest of a 3×3.
    bool found = false;
    for (int dy = -1; dy <= 1 && !found; ++dy)
      for (int dx = -1; dx <= 1 && !found; ++dx) {
        const auto p =
            pixel(image, std::clamp(x + dx, 0, kWidth - 1), std::clamp(y + dy, 0, kHeight - 1));
        const int strongest = static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
        const int expected =
            static_cast<int>(std::max_element(colour.begin(), colour.end()) - colour.begin());
        const int weakest = static_cast<int>(std::min_element(p.begin(), p.end()) - p.begin());
        const int expectedWeakest =
            static_cast<int>(std::min_element(colour.begin(), colour.end()) - colour.begin());
        found = strongest == expected && weakest == expectedWeakest &&
                p[strongest] - p[weakest] > contrast;
      }
    EXPECT_TRUE(found) << what << " at pixel (" << x << ", " << y << ") is not "
                       << "the expected colour";
  }

  core::io::Take walk;
  core::Trajectories positions;
};

TEST_F(Render, OneSkeleton) {
  OffscreenWindow window(kWidth, kHeight);
  SceneView view;
  view.addCharacter(character(positions));
  window.show(view.renderer());
  view.setFrame(120);
  view.frameCamera(120, 120, window.aspect());
  auto image = window.capture();
  // The head and both feet are drawn in the character's colour where they project.
  for (const char* j : {"Head", "LeftAnkle", "RightAnkle", "LeftWrist"})
    expectColourAt(image, view.toPixel(view.jointPosition(0, joint(j))), characterColor(0), j);
  // The character fills the frame: its head is in the upper part, its feet in the lower.
  EXPECT_GT(view.toPixel(view.jointPosition(0, joint("Head"))).y(), 0.75 * kHeight);
  EXPECT_LT(view.toPixel(view.jointPosition(0, joint("LeftAnkle"))).y(), 0.25 * kHeight);
  expectNotBlank(image);

  // The same frame renders within the tolerance (llvmpipe draws the same pixels every time), and
  // a different posture far above it: the baseline comparisons can pass and can fail.
  EXPECT_LE(compareImages(window.capture(), image).error, kRenderTolerance);
  view.setFrame(150);
  EXPECT_GT(compareImages(window.capture(), image).error, 5 * kRenderTolerance);
}

TEST_F(Render, AnRgbaBaselineIsComparedByItsColour) {
  OffscreenWindow window(160, 90);
  SceneView view;
  view.addCharacter(character(positions));
  window.show(view.renderer());
  view.frameCamera(120, 120, window.aspect());
  view.setFrame(120);
  auto image = window.capture();
  // The same pixels with an opaque alpha channel, as an image editor may save a baseline.
  auto rgba = vtkSmartPointer<vtkImageData>::New();
  rgba->SetDimensions(160, 90, 1);
  rgba->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 160; ++x) {
      const auto p = pixel(image, x, y);
      for (int c = 0; c < 3; ++c) rgba->SetScalarComponentFromDouble(x, y, 0, c, p[c]);
      rgba->SetScalarComponentFromDouble(x, y, 0, 3, 255);
    }
  const ImageComparison c = compareImages(image, rgba);
  EXPECT_TRUE(c.sameSize);
  EXPECT_EQ(c.error, 0);
}

TEST_F(Render, CameraFramedForARangeShowsItsLastFrames) {
  // A video frames the camera once for the whole range; the walker must stay inside the clip
  // planes at its far end, not only where it stood when the camera was placed.
  OffscreenWindow window(kWidth, kHeight);
  SceneView view;
  view.addCharacter(character(positions));
  window.show(view.renderer());
  view.frameCamera(0, positions.frameCount() - 1, window.aspect());
  for (int f : {0, 480, positions.frameCount() - 1}) {
    view.setFrame(f);
    auto image = window.capture();
    expectColourAt(image, view.toPixel(view.jointPosition(0, joint("Head"))), characterColor(0),
                   "head at frame " + std::to_string(f));
  }
}

TEST_F(Render, TwoCharactersSideBySide) {
  OffscreenWindow window(kWidth, kHeight);
  SceneView view;
  view.addCharacter(character(positions));
  core::Trajectories beside = positions;  // 70 % as tall, 0.8 m to the side
  for (int f = 0; f < beside.frameCount(); ++f)
    for (int j = 0; j < beside.jointCount(); ++j) {
      const Eigen::Vector3d p = positions.position(j, f);
      beside.setPosition(j, f, {p.x(), 0.7 * p.y(), p.z() - 14});
    }
  view.addCharacter(character(beside));
  window.show(view.renderer());
  view.setFrame(60);
  view.frameCamera(60, 60, window.aspect());
  auto image = window.capture();
  for (int c = 0; c < 2; ++c)
    expectColourAt(image, view.toPixel(view.jointPosition(c, joint("Head"))), characterColor(c),
                   "head of character " + std::to_string(c));
  expectNotBlank(image);
}

TEST_F(Render, TrajectoriesAndGhosts) {
  OffscreenWindow window(kWidth, kHeight);
  SceneView view;
  const core::Trajectories filtered =
      core::cartoonFilter(positions, {0.1, core::SigmaUnit::Seconds}, 0.03, walk.motion.fps());
  view.addCharacter(character(filtered));
  const int first = 0, last = 239;
  for (const char* j : {"LeftWrist", "RightAnkle"}) {
    view.addTrajectory(0, joint(j), positions, first, last, TrajectoryStyle::Original);
    view.addTrajectory(0, joint(j), filtered, first, last, TrajectoryStyle::Modified);
  }
  view.addGhost(0, filtered, first, kStartGhost);
  view.addGhost(0, filtered, last, kEndGhost);
  const std::vector<Eigen::Vector3d> markers{filtered.position(joint("LeftWrist"), last)};
  view.addMarkers(markers, kTargetMarker);
  window.show(view.renderer());
  view.setFrame(120);
  view.frameCamera(first, last, window.aspect());
  auto image = window.capture();
  // The start ghost's head is blue, the end ghost's red, the character between them.
  expectColourAt(image, view.toPixel(filtered.position(joint("Head"), first)), kStartGhost,
                 "start ghost head");
  expectColourAt(image, view.toPixel(filtered.position(joint("Head"), last)), kEndGhost,
                 "end ghost head");
  expectColourAt(image, view.toPixel(view.jointPosition(0, joint("Head"))), characterColor(0),
                 "character head");
  expectNotBlank(image);
}

class Plot : public Render {
 protected:
  Image draw(ChartView& view) {
    OffscreenWindow window(kWidth, kHeight);
    window.show(view.renderer());
    return window.capture();
  }
  PlotContext context() const {
    PlotContext c;
    for (int j = 0; j < walk.skeleton.jointCount(); ++j)
      c.jointNames.push_back(walk.skeleton.name(j));
    c.frameTime = walk.motion.frameTime();
    c.unit = lengthUnitLabel(walk.skeleton.lengthUnit().metresPerUnit);
    return c;
  }
  // A data point is drawn in the given colour.
  void expectPlotted(ChartView& view, vtkImageData* image, double x, double y, const Rgb& colour,
                     const std::string& what) {
    const auto [px, py] = view.toScreen(x, y);
    expectColourAt(image, {px, py}, colour, what);
  }
};

TEST_F(Plot, Trajectory) {
  ChartView view;
  const core::Trajectories filtered =
      core::cartoonFilter(positions, {0.1, core::SigmaUnit::Seconds}, 0.03, walk.motion.fps());
  plotTrajectories(view, context(), positions, filtered, {joint("LeftWrist")});
  auto image = draw(view);
  const int f = 300;
  expectPlotted(view, image, f * walk.motion.frameTime(),
                filtered.position(joint("LeftWrist"), f).y(), seriesColor(1),
                "LeftWrist y filtered");
  expectNotBlank(image);
}

TEST_F(Plot, Response) {
  ChartView view;
  const core::Trajectories response =
      core::logResponse(positions, {0.1, core::SigmaUnit::Seconds}, walk.motion.fps());
  plotResponses(view, context(), response, {joint("LeftWrist"), joint("RightAnkle")});
  expectNotBlank(draw(view));
}

TEST_F(Plot, BoneLength) {
  ChartView view;
  const core::Trajectories filtered =
      core::cartoonFilter(positions, {0.1, core::SigmaUnit::Seconds}, 0.03, walk.motion.fps());
  const core::BoneLengthSignals before = core::boneLengths(walk.skeleton, positions, filtered);
  core::BoneLengthSignals after = before;
  after.relative *= 0.1;  // a stand-in for the IK result: the test is of the drawing
  plotBoneLengths(view, context(), before, after, {});
  expectNotBlank(draw(view));
}

TEST_F(Plot, SegmentsAtDoubleScale) {
  ChartView view(2.0);
  const segmentation::Cue cue =
      segmentation::computeCue(walk.skeleton, positions, walk.motion.fps());
  const std::vector<int> cuts{299, 599};
  auto segments = segmentation::segmentsFromCuts(cuts, positions.frameCount(), cue);
  const char* labels[] = {"walk", "walk on", "walk more"};
  for (std::size_t i = 0; i < segments.size(); ++i) segments[i].label = labels[i];
  plotSegments(view, context(), cue, segments);
  auto image = draw(view);
  // The first band is light blue, the second light orange, under the cue line.
  expectColourAt(
      image,
      [&] {
        // At 0.4 s the cue is still 0 (half its shortest window), so no line crosses there.
        const auto [x, y] = view.toScreen(0.4, view.yMax() * 0.5 + view.yMin() * 0.5);
        return Eigen::Vector2d(x, y);
      }(),
      {0.55, 0.75, 0.95}, "first band", 20);  // light: blended at 35 % over white
  expectNotBlank(image);
}

TEST(Display, NoServerIsAClearError) {
  const char* saved = std::getenv("DISPLAY");
  const std::string keep = saved ? saved : "";
  setenv("DISPLAY", ":4093", 1);  // nothing listens there
  try {
    requireDisplay("trajex render x.bvh");
    ADD_FAILURE() << "expected NoDisplayError";
  } catch (const NoDisplayError& e) {
    EXPECT_NE(std::string(e.what()).find("xvfb-run"), std::string::npos) << e.what();
  }
  unsetenv("DISPLAY");
  EXPECT_THROW(requireDisplay("x"), NoDisplayError);
  if (saved) setenv("DISPLAY", keep.c_str(), 1);
}

TEST(Offscreen, SizesAreChecked) {
  EXPECT_EQ(parseSize("1280x720"), std::make_pair(1280, 720));
  for (const char* bad : {"1280", "x720", "1280x", "12x720", "1280x720x3", "axb", "99999x10"})
    EXPECT_THROW(parseSize(bad), core::InputError) << bad;
}

}  // namespace
}  // namespace trajex::vis
