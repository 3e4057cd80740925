#pragma once

// MP4 (H.264) and WebM (VP9) behind the VideoEncoder interface. The encoding itself is in
// trajex's FFmpeg video module (ffmpeg_video.h says why it is a module), loaded here the first
// time it is needed: from $TRAJEX_FFMPEG_MODULE when set, else beside the installed program
// (LIBDIR/trajex), else from the build tree trajex was built in.

#include <string>

#include "trajex/core/io/formats.h"
#include "video_encoder.h"

struct TrajexFfmpegVideo;

namespace trajex::vis {

class FfmpegEncoder : public VideoEncoder {
 public:
  // Writes `format` (Mp4 or Webm) to `fd` (see TrajexFfmpegVideoApi::open). Throws
  // std::runtime_error when FFmpeg refuses the size, the rate or the encoder.
  FfmpegEncoder(int fd, core::io::WriterFormat format, int width, int height, double fps);
  ~FfmpegEncoder() override;
  FfmpegEncoder(const FfmpegEncoder&) = delete;
  FfmpegEncoder& operator=(const FfmpegEncoder&) = delete;

  void add(vtkImageData* frame) override;
  void finish() override;

  // Throws core::InputError naming `where` when the module cannot be loaded or this FFmpeg has
  // no encoder for `format`: before any frame is rendered.
  static void checkAvailable(core::io::WriterFormat format, const std::string& where);

 private:
  TrajexFfmpegVideo* video_ = nullptr;
};

}  // namespace trajex::vis
