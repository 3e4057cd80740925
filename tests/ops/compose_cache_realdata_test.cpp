// Scenes rebuilt after an edit, as the desktop application rebuilds them: characters reused from
// the cache, and previews around the frame on screen, on real takes.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

#include "test_data.h"
#include "trajex/ops/compose.h"
#include "trajex/ops/load.h"

namespace trajex::ops {
namespace {

// The largest distance between two characters' joints over scene frames [first, last].
double largestGap(const ComposedCharacter& a, const ComposedCharacter& b, int first, int last) {
  const core::Trajectories pa = positions(a.take), pb = positions(b.take);
  double worst = 0;
  for (int f = first; f <= last; ++f)
    for (int j = 0; j < pa.jointCount(); ++j)
      worst = std::max(worst, (pa.position(j, f) - pb.position(j, f)).norm());
  return worst;
}

// 86_01 (4,579 frames) stretched at the right wrist, with a 6-year-old walking beside it.
scene::Scene adultAndChild(const std::string& amc, const std::string& asf) {
  scene::Scene s;
  scene::CharacterSpec adult;
  adult.name = "adult";
  adult.file = amc;
  adult.skeleton = asf;
  scene::ExaggerateSpec e;
  e.stretch = 2;
  e.joints = {"rwrist"};
  e.first = 1000;
  e.last = 1400;
  adult.exaggerate = e;
  scene::CharacterSpec child = adult;
  child.name = "child";
  child.exaggerate.reset();
  child.retarget = scene::RetargetSpec{};
  child.retarget->age = 6;
  child.offset = {20, 0, 0};
  s.characters = {adult, child};
  return s;
}

// A character the cache holds is the one a build from scratch makes, placed anew when only its
// place changed; one whose file changed on disk is read and built again.
TEST(ComposeCacheRealData, ReusedCharactersAreThoseBuiltFromScratch) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const std::filesystem::path copy = std::filesystem::path(testing::TempDir()) / "cache_86_01.amc";
  std::filesystem::copy_file(dir + "/asf-amc/86/86_01.amc", copy,
                             std::filesystem::copy_options::overwrite_existing);
  scene::Scene s = adultAndChild(copy.string(), dir + "/asf-amc/86/86.asf");
  CharacterCache cache;
  ComposeOptions cached;
  cached.cache = &cache;
  compose(s, cached);
  // The child moved in space and time: nothing is solved again.
  s.characters[1].offset = {-15, 0, 30};
  s.characters[1].headingDeg = 40;
  s.characters[1].timeOffsetS = 0.5;
  const auto start = std::chrono::steady_clock::now();
  const ComposeResult reused = compose(s, cached);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ComposeResult scratch = compose(s);
  ASSERT_EQ(reused.characters.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(reused.characters[i].take.motion.frameCount(),
              scratch.characters[i].take.motion.frameCount());
    EXPECT_LT(largestGap(reused.characters[i], scratch.characters[i], 0,
                         scratch.characters[i].take.motion.frameCount() - 1),
              1e-9);
  }
  std::cout << "placing both characters from the cache: " << seconds << " s\n";
  // The file changed: built again, from what the file now holds (its frames cut short).
  {
    std::ifstream in(copy);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t cut = text.find("\n2001\r\n");
    ASSERT_NE(cut, std::string::npos);
    std::ofstream(copy, std::ios::trunc) << text.substr(0, cut + 1);
  }
  std::filesystem::last_write_time(
      copy, std::filesystem::last_write_time(copy) + std::chrono::seconds(5));
  const ComposeResult reread = compose(s, cached);
  EXPECT_EQ(reread.characters[0].take.motion.frameCount(), 2000);
}

// A preview around a frame solves the IK chunks there only, and its frames there are the whole
// build's: for the stretched adult (far from its edit, at its end frame, and inside its range
// where the passes that meet the end point re-aim it) and for a new child.
TEST(ComposeCacheRealData, APreviewsFramesAreTheWholeBuildsThere) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const scene::Scene s = adultAndChild(dir + "/asf-amc/86/86_01.amc", dir + "/asf-amc/86/86.asf");
  const ComposeResult whole = compose(s);
  // The frame shown, and a stretched frame in a chunk its preview does not solve (or −1).
  for (const auto& [frame, away] :
       {std::pair{2000, 1300}, std::pair{1400, 1150}, std::pair{1100, -1}}) {
    SCOPED_TRACE(frame);
    ComposeOptions options;
    options.previewFrame = frame;
    const ComposeResult preview = compose(s, options);
    EXPECT_TRUE(preview.preview);
    const int around = 30;  // 0.25 s at 120 fps
    for (int i = 0; i < 2; ++i)
      EXPECT_LT(
          largestGap(preview.characters[i], whole.characters[i], frame - around, frame + around),
          1e-9)
          << s.characters[i].name;
    // Away from it (another chunk), the input's pose: not the stretched arm.
    if (away >= 0) {
      EXPECT_GT(largestGap(preview.characters[0], whole.characters[0], away, away), 0.1);
    }
  }
}

}  // namespace
}  // namespace trajex::ops
