#include "theora_encoder.h"

#include <ogg/ogg.h>
#include <theora/theoraenc.h>
#include <vtkImageData.h>

#include <cmath>
#include <stdexcept>

namespace trajex::vis {

struct TheoraEncoder::State {
  th_info info;
  th_enc_ctx* encoder = nullptr;
  ogg_stream_state stream;
};

TheoraEncoder::TheoraEncoder(std::ostream& out, int width, int height, double fps)
    : out_(out), state_(new State), width_(width), height_(height) {
  frameWidth_ = (width + 15) & ~15;  // Theora codes whole 16x16 macroblocks
  frameHeight_ = (height + 15) & ~15;
  th_info_init(&state_->info);
  th_info& info = state_->info;
  info.frame_width = static_cast<ogg_uint32_t>(frameWidth_);
  info.frame_height = static_cast<ogg_uint32_t>(frameHeight_);
  info.pic_width = static_cast<ogg_uint32_t>(width);
  info.pic_height = static_cast<ogg_uint32_t>(height);
  info.pic_x = info.pic_y = 0;
  info.colorspace = TH_CS_UNSPECIFIED;
  info.pixel_fmt = TH_PF_420;
  info.target_bitrate = 0;
  info.quality = 48;  // of 63: sharp lines and text without a huge file
  info.fps_numerator = static_cast<ogg_uint32_t>(std::lround(fps * 1000));
  info.fps_denominator = 1000;
  info.aspect_numerator = info.aspect_denominator = 1;
  state_->encoder = th_encode_alloc(&info);
  if (!state_->encoder) {
    delete state_;
    state_ = nullptr;
    throw std::runtime_error("libtheora refused the video size or rate");
  }
  int fastest = 0;
  th_encode_ctl(state_->encoder, TH_ENCCTL_GET_SPLEVEL_MAX, &fastest, sizeof fastest);
  th_encode_ctl(state_->encoder, TH_ENCCTL_SET_SPLEVEL, &fastest, sizeof fastest);
  ogg_stream_init(&state_->stream, 0x7472616a);  // "traj"
  // Headers: the first packet alone on the first page, the others flushed after it.
  th_comment comment;
  th_comment_init(&comment);
  ogg_packet packet;
  bool first = true;
  while (th_encode_flushheader(state_->encoder, &comment, &packet) > 0) {
    ogg_stream_packetin(&state_->stream, &packet);
    if (first) writePages(true);
    first = false;
  }
  th_comment_clear(&comment);
  writePages(true);
  y_.resize(static_cast<std::size_t>(frameWidth_) * frameHeight_);
  cb_.resize(y_.size() / 4);
  cr_.resize(y_.size() / 4);
}

TheoraEncoder::~TheoraEncoder() {
  if (state_) {
    th_encode_free(state_->encoder);
    ogg_stream_clear(&state_->stream);
    delete state_;
  }
}

void TheoraEncoder::writePages(bool flush) {
  ogg_page page;
  while (flush ? ogg_stream_flush(&state_->stream, &page)
               : ogg_stream_pageout(&state_->stream, &page)) {
    out_.write(reinterpret_cast<const char*>(page.header), page.header_len);
    out_.write(reinterpret_cast<const char*>(page.body), page.body_len);
    if (!out_) throw std::runtime_error("cannot write the video (disk full?)");
  }
}

void TheoraEncoder::submit(bool last) {
  th_ycbcr_buffer planes;
  planes[0] = {frameWidth_, frameHeight_, frameWidth_, y_.data()};
  planes[1] = {frameWidth_ / 2, frameHeight_ / 2, frameWidth_ / 2, cb_.data()};
  planes[2] = {frameWidth_ / 2, frameHeight_ / 2, frameWidth_ / 2, cr_.data()};
  if (th_encode_ycbcr_in(state_->encoder, planes) != 0)
    throw std::runtime_error("libtheora rejected a frame");
  ogg_packet packet;
  while (th_encode_packetout(state_->encoder, last ? 1 : 0, &packet) > 0)
    ogg_stream_packetin(&state_->stream, &packet);
  writePages(last);
}

void TheoraEncoder::add(vtkImageData* frame) {
  int d[3];
  frame->GetDimensions(d);
  if (d[0] != width_ || d[1] != height_ || frame->GetNumberOfScalarComponents() < 3)
    throw std::runtime_error("video frames must all be the same RGB size");
  if (pending_) submit(false);
  const auto* rgb = static_cast<const unsigned char*>(frame->GetScalarPointer());
  const int components = frame->GetNumberOfScalarComponents();
  // BT.601 studio-range Y'CbCr, rows top first (VTK's go bottom up), chroma averaged over 2x2;
  // the padding to whole macroblocks repeats the last row and column.
  auto pixel = [&](int x, int y) {
    x = std::min(x, width_ - 1);
    y = std::min(y, height_ - 1);
    return rgb + (static_cast<std::size_t>(height_ - 1 - y) * width_ + x) * components;
  };
  for (int y = 0; y < frameHeight_; ++y)
    for (int x = 0; x < frameWidth_; ++x) {
      const unsigned char* p = pixel(x, y);
      y_[static_cast<std::size_t>(y) * frameWidth_ + x] =
          static_cast<unsigned char>(((66 * p[0] + 129 * p[1] + 25 * p[2] + 128) >> 8) + 16);
    }
  for (int y = 0; y < frameHeight_ / 2; ++y)
    for (int x = 0; x < frameWidth_ / 2; ++x) {
      int r = 0, g = 0, b = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const unsigned char* p = pixel(2 * x + dx, 2 * y + dy);
          r += p[0];
          g += p[1];
          b += p[2];
        }
      const std::size_t at = static_cast<std::size_t>(y) * (frameWidth_ / 2) + x;
      cb_[at] = static_cast<unsigned char>(((-38 * r - 74 * g + 112 * b + 512) >> 10) + 128);
      cr_[at] = static_cast<unsigned char>(((112 * r - 94 * g - 18 * b + 512) >> 10) + 128);
    }
  pending_ = true;
}

void TheoraEncoder::finish() {
  if (pending_) submit(true);
  pending_ = false;
  writePages(true);
}

}  // namespace trajex::vis
