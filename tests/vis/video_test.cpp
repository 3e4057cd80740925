// MP4 (H.264) and WebM (VP9) video through FFmpeg's libraries, checked with FFmpeg's own
// programs: ffprobe for the codec, the size, the frame count and the frame rate; ffmpeg to
// decode frames back to RGB for their colours and orientation. The last test renders a real
// take through the command line (an X server and the real data needed).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "process.h"
#include "test_data.h"
#include "trajex/core/error.h"
#include "trajex/vis/image.h"
#include "trajex/vis/offscreen.h"

namespace trajex::vis {
namespace {

namespace fs = std::filesystem;

using Rgb = std::array<int, 3>;

using trajex::test::slurp;

// Runs a shell command; its exit code and standard output.
std::pair<int, std::string> shell(const std::string& command, const fs::path& out) {
  const int status = std::system((command + " >" + out.string() + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out)};
}

// An image in picture orientation (row 0 at the top) made into VTK's bottom-up rows.
vtkNew<vtkImageData> picture(int w, int h, Rgb (*colour)(int x, int y, int w, int h)) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Rgb c = colour(x, y, w, h);
      unsigned char* px = p + (static_cast<std::size_t>(h - 1 - y) * w + x) * 3;
      for (int k = 0; k < 3; ++k) px[k] = static_cast<unsigned char>(c[k]);
    }
  return image;
}

// Top half red, bottom half blue, the last column green: which way up and what was cut.
Rgb quadrants(int x, int y, int w, int h) {
  if (x == w - 1) return {40, 200, 60};
  return y < h / 2 ? Rgb{200, 40, 40} : Rgb{40, 60, 200};
}

class Video : public ::testing::Test {
 protected:
  void SetUp() override { dir = trajex::test::freshTestFolder("video"); }
  void TearDown() override { fs::remove_all(dir); }

  // ffprobe's view of the video stream, with the frames counted by decoding them all.
  nlohmann::json probe(const fs::path& video) {
    const auto [code, out] = shell(
        std::string(TRAJEX_FFPROBE) +
            " -v error -count_frames -select_streams v:0 -show_streams -show_format -of json " +
            video.string(),
        dir / "probe.txt");
    EXPECT_EQ(code, 0) << out;
    const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << out;
    return j;
  }
  // Frame `index` decoded to RGB by ffmpeg, rows from the top.
  std::vector<unsigned char> decode(const fs::path& video, int index, int w, int h) {
    const fs::path raw = dir / "frame.rgb";
    const auto [code, out] = shell(
        std::string(TRAJEX_FFMPEG) + " -v error -y -i " + video.string() + " -vf 'select=eq(n\\," +
            std::to_string(index) + ")' -frames:v 1 -f rawvideo -pix_fmt rgb24 " + raw.string(),
        dir / "ffmpeg.txt");
    EXPECT_EQ(code, 0) << out;
    const std::string bytes = slurp(raw);
    EXPECT_EQ(bytes.size(), static_cast<std::size_t>(w) * h * 3);
    return {bytes.begin(), bytes.end()};
  }
  static Rgb at(const std::vector<unsigned char>& rgb, int w, int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3;
    if (i + 2 >= rgb.size()) return {-1, -1, -1};
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void writeVideo(const fs::path& path, int w, int h, double fps, int frames) {
    VideoWriter writer(path.string(), fps);
    for (int i = 0; i < frames; ++i) writer.add(picture(w, h, quadrants));
    writer.finish();
  }
  bool onlyFile(const fs::path& path) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path() != path && e.path().extension() != ".txt" && e.path().extension() != ".rgb")
        return false;
    return true;
  }

  fs::path dir;
};

struct Case {
  const char* extension;
  const char* codec;
  double fps;
  const char* rate;  // as ffprobe states it
};

TEST_F(Video, CodecSizeFrameCountAndRateAreWhatWasAsked) {
  for (const Case& c : {Case{".mp4", "h264", 30, "30/1"}, Case{".mp4", "h264", 120, "120/1"},
                        Case{".mp4", "h264", 29.97, "2997/100"}, Case{".webm", "vp9", 30, "30/1"},
                        Case{".webm", "vp9", 24, "24/1"}, Case{".webm", "vp9", 120, "120/1"}}) {
    SCOPED_TRACE(std::string(c.extension) + " at " + c.rate);
    const fs::path video = dir / (std::string("v") + c.extension);
    const int frames = 25;
    writeVideo(video, 160, 90, c.fps, frames);
    const nlohmann::json j = probe(video);
    ASSERT_EQ(j["streams"].size(), 1u);
    const nlohmann::json& s = j["streams"][0];
    EXPECT_EQ(s["codec_name"], c.codec);
    EXPECT_EQ(s["width"], 160);
    EXPECT_EQ(s["height"], 90);
    EXPECT_EQ(s["pix_fmt"], "yuv420p");
    EXPECT_EQ(s["nb_read_frames"], std::to_string(frames));
    EXPECT_EQ(s["r_frame_rate"], c.rate);
    EXPECT_EQ(s["avg_frame_rate"], c.rate);
    // The last frame lasts its 1 / fps too: the video is frames / fps long (WebM: to its
    // millisecond clock).
    EXPECT_NEAR(std::stod(j["format"]["duration"].get<std::string>()), frames / c.fps, 1e-3);
    EXPECT_TRUE(onlyFile(video)) << "a temporary file was left behind";
    fs::remove(video);
  }
}

TEST_F(Video, Mp4HasItsIndexFirstForStreaming) {
  const fs::path video = dir / "v.mp4";
  writeVideo(video, 64, 48, 30, 10);
  const std::string bytes = slurp(video);
  // faststart: the moov box (the index) comes before mdat (the frames).
  const std::size_t moov = bytes.find("moov"), mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
}

TEST_F(Video, ColoursOrientationAndOddSizes) {
  for (const char* extension : {".mp4", ".webm"}) {
    SCOPED_TRACE(extension);
    for (const auto& [w, h] : {std::pair{120, 80}, std::pair{121, 81}}) {
      const fs::path video = dir / (std::string("v") + extension);
      writeVideo(video, w, h, 30, 5);
      // 4:2:0 needs even sizes: an odd width loses its last column, an odd height its bottom row.
      const int ew = w & ~1, eh = h & ~1;
      const nlohmann::json j = probe(video);
      EXPECT_EQ(j["streams"][0]["width"], ew);
      EXPECT_EQ(j["streams"][0]["height"], eh);
      const auto rgb = decode(video, 2, ew, eh);
      // Away from the edges between colours: the top is red, the bottom blue, as the picture
      // was (VTK's rows are bottom up); within a few levels (BT.709 both ways, lossy codec).
      const Rgb top = at(rgb, ew, ew / 4, eh / 4), bottom = at(rgb, ew, ew / 4, 3 * eh / 4);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(top[k], quadrants(0, 0, w, h)[k], 6) << k;
        EXPECT_NEAR(bottom[k], quadrants(0, h - 1, w, h)[k], 6) << k;
      }
      // The green last column is kept at an even width and is the one cut at an odd width.
      const Rgb right = at(rgb, ew, ew - 1, eh / 4);
      if (w % 2 == 0)
        EXPECT_GT(right[1], 120) << "green column";
      else
        EXPECT_LT(right[1], 120) << "the odd column should be gone";
      fs::remove(video);
    }
  }
}

TEST_F(Video, NothingIsLeftBehindOnFailure) {
  const fs::path video = dir / "broken.mp4";
  {
    VideoWriter writer(video.string(), 30);
    writer.add(picture(64, 48, quadrants));
    writer.add(picture(80, 48, quadrants));  // another size
    EXPECT_THROW(
        {
          for (int i = 0; i < 10; ++i) writer.add(picture(64, 48, quadrants));
          writer.finish();
        },
        core::InputError);
  }
  EXPECT_FALSE(fs::exists(video));
  {
    VideoWriter unfinished((dir / "unfinished.webm").string(), 30);
    unfinished.add(picture(64, 48, quadrants));
  }
  EXPECT_FALSE(fs::exists(dir / "unfinished.webm"));
  EXPECT_TRUE(onlyFile(dir / "none")) << "a temporary file was left behind";
  // An extension no video writer has is refused before anything is written.
  EXPECT_THROW(VideoWriter((dir / "v.avi").string(), 30), core::InputError);
}

TEST_F(Video, AMissingEncoderIsAClearErrorBeforeAnythingIsRendered) {
  // Without the FFmpeg module (or an FFmpeg without the encoder) render stops with exit code 2,
  // naming the option, before it needs a display or renders a frame.
  const fs::path video = dir / "v.mp4";
  const auto [code, out] =
      shell("env -u DISPLAY TRAJEX_FFMPEG_MODULE=" + (dir / "missing.so").string() + " " +
                TRAJEX_CLI + " render " + trajex::test::projectDataDir() +
                "/demo/walk.bvh --frames 0:10 -o " + video.string(),
            dir / "render.txt");
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("--output: cannot load trajex's FFmpeg video module"), std::string::npos)
      << out;
  EXPECT_NE(out.find("missing.so"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(video));
}

TEST_F(Video, ARealTakeRendersToMp4AndWebmLikeItsPng) {
  TRAJEX_REQUIRE_REAL_DATA(data);
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    if (trajex::test::runningInCi()) FAIL() << "no X display in CI";
    GTEST_SKIP() << "no X display: run under xvfb-run";
  }
  const std::string take = data + "/asf-amc/02/02_01.amc";
  const std::string cli = TRAJEX_CLI;
  // The same frames as PNGs (the camera frames the whole range, as for the video).
  const fs::path pngs = dir / "frames";
  auto [code, out] =
      shell(cli + " render " + take + " --frames 0:60 --size 320x180 -o " + pngs.string(),
            dir / "render.txt");
  ASSERT_EQ(code, 0) << out;
  const Image still = readPng((pngs / "frame_00000.png").string());
  for (const auto& [extension, codec] : {std::pair{".mp4", "h264"}, std::pair{".webm", "vp9"}}) {
    SCOPED_TRACE(extension);
    const fs::path video = dir / (std::string("walk") + extension);
    // Half a second of the 120 fps take at 30 video frames per second: frames 0, 4, ..., 60.
    std::tie(code, out) =
        shell(cli + " render " + take + " --frames 0:60 --video-fps 30 --size 320x180 -o " +
                  video.string(),
              dir / "render.txt");
    ASSERT_EQ(code, 0) << out;
    const int frames = static_cast<int>(std::lround(60 / 120.0 * 30)) + 1;
    EXPECT_NE(out.find("(" + std::to_string(frames) + " frames, 320x180)"), std::string::npos)
        << out;
    const nlohmann::json j = probe(video);
    const nlohmann::json& s = j["streams"][0];
    EXPECT_EQ(s["codec_name"], codec);
    EXPECT_EQ(s["width"], 320);
    EXPECT_EQ(s["height"], 180);
    EXPECT_EQ(s["nb_read_frames"], std::to_string(frames));
    EXPECT_EQ(s["r_frame_rate"], "30/1");
    EXPECT_EQ(s["avg_frame_rate"], "30/1");
    // The first frame decodes to the PNG of frame 0: a flipped, shifted or miscoloured picture
    // would differ by tens of levels over the skeleton and the grid.
    const auto rgb = decode(video, 0, 320, 180);
    ASSERT_EQ(rgb.size(), 320u * 180 * 3);
    vtkImageData* reference = still.get();
    ASSERT_NE(reference, nullptr);
    const auto* ref = static_cast<const unsigned char*>(reference->GetScalarPointer());
    const int components = reference->GetNumberOfScalarComponents();
    double sum = 0;
    for (int y = 0; y < 180; ++y)
      for (int x = 0; x < 320; ++x)
        for (int k = 0; k < 3; ++k)
          sum += std::abs(static_cast<int>(rgb[(static_cast<std::size_t>(y) * 320 + x) * 3 + k]) -
                          ref[(static_cast<std::size_t>(179 - y) * 320 + x) * components + k]);
    const double mean = sum / (320.0 * 180 * 3);
    // (About 2 levels here; the picture one pixel off is 5.6, the next video frame 5.9, upside
    // down 26.)
    EXPECT_LT(mean, 3.5) << "mean difference per channel from the PNG, in levels of 255";
    RecordProperty(std::string("mean_difference") + extension, std::to_string(mean));
    std::printf("%s: first frame differs from the PNG by %.2f levels on average\n", extension,
                mean);
  }
}

}  // namespace
}  // namespace trajex::vis
