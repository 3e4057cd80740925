// The Ogg Theora encoder: its files decode (libtheora's own decoder) to the frames, size and
// colours that went in.

#include <gtest/gtest.h>
#include <ogg/ogg.h>
#include <theora/theoradec.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../../vis/src/theora_encoder.h"

namespace trajex::vis {
namespace {

vtkNew<vtkImageData> solid(int w, int h, unsigned char r, unsigned char g, unsigned char b) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int i = 0; i < w * h; ++i) {
    p[3 * i] = r;
    p[3 * i + 1] = g;
    p[3 * i + 2] = b;
  }
  return image;
}

struct Decoded {
  int frames = 0, width = 0, height = 0;
  double fps = 0;
  std::vector<int> centreLuma;  // Y' at the picture's centre, per frame
};

Decoded decode(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ogg_sync_state sync;
  ogg_sync_init(&sync);
  char* buffer = ogg_sync_buffer(&sync, static_cast<long>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), buffer);
  ogg_sync_wrote(&sync, static_cast<long>(bytes.size()));
  ogg_stream_state stream;
  bool streamReady = false;
  th_info info;
  th_comment comment;
  th_setup_info* setup = nullptr;
  th_info_init(&info);
  th_comment_init(&comment);
  th_dec_ctx* decoder = nullptr;
  Decoded out;
  ogg_page page;
  while (ogg_sync_pageout(&sync, &page) == 1) {
    if (!streamReady) {
      ogg_stream_init(&stream, ogg_page_serialno(&page));
      streamReady = true;
    }
    ogg_stream_pagein(&stream, &page);
    ogg_packet packet;
    while (ogg_stream_packetout(&stream, &packet) == 1) {
      if (!decoder) {
        if (th_decode_headerin(&info, &comment, &setup, &packet) > 0) continue;
        decoder = th_decode_alloc(&info, setup);
        out.width = static_cast<int>(info.pic_width);
        out.height = static_cast<int>(info.pic_height);
        out.fps = static_cast<double>(info.fps_numerator) / info.fps_denominator;
      }
      ogg_int64_t granule = 0;
      const int result = th_decode_packetin(decoder, &packet, &granule);
      if (result == 0) {
        th_ycbcr_buffer planes;
        th_decode_ycbcr_out(decoder, planes);
        out.centreLuma.push_back(
            planes[0].data[(out.height / 2) * planes[0].stride + out.width / 2]);
        ++out.frames;
      } else if (result == TH_DUPFRAME) {  // an unchanged frame is sent as an empty packet
        out.centreLuma.push_back(out.centreLuma.empty() ? -1 : out.centreLuma.back());
        ++out.frames;
      }
    }
  }
  if (decoder) th_decode_free(decoder);
  th_setup_free(setup);
  th_comment_clear(&comment);
  th_info_clear(&info);
  if (streamReady) ogg_stream_clear(&stream);
  ogg_sync_clear(&sync);
  return out;
}

TEST(Theora, FilesDecodeToTheFramesThatWentIn) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "trajex_theora_test.ogv").string();
  {
    std::ofstream file(path, std::ios::binary);
    TheoraEncoder encoder(file, 100, 60, 30);  // not whole macroblocks on purpose
    for (int i = 0; i < 12; ++i) {
      auto frame = i < 6 ? solid(100, 60, 200, 50, 50) : solid(100, 60, 250, 250, 250);
      encoder.add(frame);
    }
    encoder.finish();
  }
  const Decoded d = decode(path);
  EXPECT_EQ(d.frames, 12);
  EXPECT_EQ(d.width, 100);
  EXPECT_EQ(d.height, 60);
  EXPECT_DOUBLE_EQ(d.fps, 30);
  ASSERT_EQ(d.centreLuma.size(), 12u);
  // BT.601: Y' = 16 + (66 R + 129 G + 25 B) / 256: 98 for (200, 50, 50), 231 for (250, 250, 250).
  EXPECT_NEAR(d.centreLuma[2], 98, 3);
  EXPECT_NEAR(d.centreLuma[10], 231, 3);
  std::filesystem::remove(path);
}

TEST(Theora, FramesOfAnotherSizeAreRefused) {
  std::ostringstream stream;
  TheoraEncoder encoder(stream, 64, 48, 25);
  encoder.add(solid(64, 48, 0, 0, 0));
  EXPECT_THROW(encoder.add(solid(32, 48, 0, 0, 0)), std::runtime_error);
  encoder.finish();
}

}  // namespace
}  // namespace trajex::vis
