// trajex's FFmpeg video module: MP4 (H.264) and WebM (VP9) through FFmpeg's libraries, behind
// the C interface of ffmpeg_video.h. libswscale converts the RGB frames to YUV 4:2:0 (BT.709,
// studio range, and the stream tagged so, so players convert back the same way), libavcodec
// encodes them with libx264 or libvpx-vp9 at a constant quality, libavformat muxes them with
// exact frame times (frame i at i / fps, the rate kept as a fraction: 30/1, 120/1, 2997/100),
// and an MP4 gets its index first ("faststart") so browsers play it while it downloads. 4:2:0
// halves colour in both directions and the encoders take even sizes only: a frame of odd width
// or height is encoded without its last column or bottom row.

#include "ffmpeg_video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/mathematics.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace {

// How each format is made: the container, the encoder and its settings. Constant quality
// (crf) rather than a bit rate: a skeleton over a grid compresses far below any fixed rate,
// and sharp lines stay sharp. A key frame every 2 s lets players seek.
struct FfmpegFormat {
  int format;             // TrajexFfmpegFormat
  const char* container;  // libavformat's name
  const char* encoder;    // libavcodec's name
  const char* codecName;  // for errors
  const char* options;    // the encoder's, "key=value:key=value"
};

constexpr FfmpegFormat kFormats[] = {
    // x264's own default quality is crf 23; 20 keeps thin bones and text crisp.
    {TRAJEX_FFMPEG_MP4, "mp4", "libx264", "H.264", "crf=20:preset=fast"},
    // libvpx needs b=0 for pure constant quality. Its realtime mode at cpu-used 6 with row
    // threads encodes 240 frames of 1280x720 walk in 2.9 s for 50.5 dB (Y PSNR), near x264's
    // 4.2 s and 51.2 dB here; its "good" mode took 24 s for 51.1 dB.
    {TRAJEX_FFMPEG_WEBM, "webm", "libvpx-vp9", "VP9",
     "crf=32:b=0:deadline=realtime:cpu-used=6:row-mt=1"},
};

const FfmpegFormat& formatRow(int format) {
  for (const FfmpegFormat& f : kFormats)
    if (f.format == format) return f;
  throw std::logic_error("the FFmpeg video module writes MP4 and WebM only");
}

// FFmpeg's messages go to the last error kept here (put in the exception that reports the
// failure) instead of stderr; informational lines (x264's statistics) are dropped.
std::mutex logMutex;
std::string lastLogLine;

void logToLastError(void* avcl, int level, const char* format, va_list args) {
  if (level > AV_LOG_ERROR) return;
  char line[1024];
  int prefix = 1;
  av_log_format_line2(avcl, level, format, args, line, sizeof line, &prefix);
  std::string text(line);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::lock_guard lock(logMutex);
  lastLogLine = text;
}

void installLog() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_callback(logToLastError); });
}

std::string takeLastLog() {
  std::lock_guard lock(logMutex);
  std::string line;
  line.swap(lastLogLine);
  return line;
}

[[noreturn]] void fail(const std::string& what, int error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(error, text, sizeof text);
  std::string message = what + ": " + text;
  if (const std::string log = takeLastLog(); !log.empty()) message += " (FFmpeg: " + log + ")";
  throw std::runtime_error(message);
}

// libavformat reads and writes through these over the file descriptor, each context with its
// own position (pread/pwrite), so the MP4 muxer's second pass can read the file it is writing.
struct FileCursor {
  int fd;
  std::int64_t position = 0;
};

int writeCursor(void* opaque, std::uint8_t* data, int size) {
  auto* c = static_cast<FileCursor*>(opaque);
  int done = 0;
  while (done < size) {
    const ssize_t n = ::pwrite(c->fd, data + done, static_cast<std::size_t>(size - done),
                               static_cast<off_t>(c->position));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return AVERROR(n < 0 ? errno : ENOSPC);
    done += static_cast<int>(n);
    c->position += n;
  }
  return size;
}

int readCursor(void* opaque, std::uint8_t* data, int size) {
  auto* c = static_cast<FileCursor*>(opaque);
  for (;;) {
    const ssize_t n =
        ::pread(c->fd, data, static_cast<std::size_t>(size), static_cast<off_t>(c->position));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return AVERROR(errno);
    if (n == 0) return AVERROR_EOF;
    c->position += n;
    return static_cast<int>(n);
  }
}

std::int64_t seekCursor(void* opaque, std::int64_t offset, int whence) {
  auto* c = static_cast<FileCursor*>(opaque);
  struct stat st {};
  if (whence & AVSEEK_SIZE) return ::fstat(c->fd, &st) == 0 ? st.st_size : AVERROR(errno);
  switch (whence & ~AVSEEK_FORCE) {
    case SEEK_SET:
      break;
    case SEEK_CUR:
      offset += c->position;
      break;
    case SEEK_END:
      if (::fstat(c->fd, &st) != 0) return AVERROR(errno);
      offset += st.st_size;
      break;
    default:
      return AVERROR(EINVAL);
  }
  if (offset < 0) return AVERROR(EINVAL);
  c->position = offset;
  return offset;
}

constexpr int kIoBufferBytes = 1 << 16;

AVIOContext* openCursor(int fd, bool write) {
  auto* buffer = static_cast<unsigned char*>(av_malloc(kIoBufferBytes));
  auto* cursor = new FileCursor{fd};
  AVIOContext* io = buffer ? avio_alloc_context(buffer, kIoBufferBytes, write ? 1 : 0, cursor,
                                                readCursor, writeCursor, seekCursor)
                           : nullptr;
  if (!io) {
    av_free(buffer);
    delete cursor;
  }
  return io;
}

void closeCursor(AVIOContext*& io) {
  if (!io) return;
  delete static_cast<FileCursor*>(io->opaque);
  av_freep(&io->buffer);
  avio_context_free(&io);
}

// The muxer opens the output again by its name for a second pass (MP4 faststart reads what it
// wrote): that name is this file, opened through another cursor.
int openAgain(AVFormatContext* s, AVIOContext** pb, const char*, int flags, AVDictionary**) {
  const int fd = *static_cast<int*>(s->opaque);
  *pb = openCursor(fd, (flags & AVIO_FLAG_WRITE) != 0);
  return *pb ? 0 : AVERROR(ENOMEM);
}

int closeAgain(AVFormatContext*, AVIOContext* pb) {
  closeCursor(pb);
  return 0;
}

}  // namespace

struct TrajexFfmpegVideo {
  int fd = -1;
  int frameWidth = 0, frameHeight = 0;  // what add() takes
  int width = 0, height = 0;            // what is encoded: even
  AVFormatContext* format = nullptr;
  AVIOContext* io = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  int scaleFormat = -1;  // the source pixel format `scale` was made for
  std::int64_t next = 0;
  bool finished = false;

  TrajexFfmpegVideo() = default;
  // Sets everything up and writes the container's header; on failure the destructor frees what
  // was made.
  void open(int fd, int format, int width, int height, double fps);
  ~TrajexFfmpegVideo() {
    sws_freeContext(scale);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      format->pb = nullptr;  // ours (AVFMT_FLAG_CUSTOM_IO)
      avformat_free_context(format);
    }
    closeCursor(io);
  }
  TrajexFfmpegVideo(const TrajexFfmpegVideo&) = delete;
  TrajexFfmpegVideo& operator=(const TrajexFfmpegVideo&) = delete;

  void add(const std::uint8_t* pixels, int w, int h, int components);
  void finish();

  // Sends a frame (null: the end) and writes every packet the encoder has ready.
  void encode(const AVFrame* in) {
    int r = avcodec_send_frame(codec, in);
    if (r < 0) fail("the encoder refused a frame", r);
    for (;;) {
      r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) fail("encoding failed", r);
      packet->duration = 1;  // one frame, in the codec's time base of 1 / fps
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      r = av_interleaved_write_frame(format, packet);
      if (r < 0) fail("cannot write the video", r);
    }
  }
};

namespace {

// Why `format` cannot be written by this FFmpeg, or "".
std::string unavailable(int format) {
  const FfmpegFormat& f = formatRow(format);
  if (!avcodec_find_encoder_by_name(f.encoder))
    return std::string("this FFmpeg (libavcodec ") + AV_STRINGIFY(LIBAVCODEC_VERSION) +
           ") has no " + f.encoder + " encoder for " + f.codecName +
           "; Debian's libavcodec59 has it, or write another video format (.ogv)";
  if (!av_guess_format(f.container, nullptr, nullptr))
    return std::string("this FFmpeg has no ") + f.container + " muxer";
  return {};
}

}  // namespace

void TrajexFfmpegVideo::open(int fd_, int formatId, int width_, int height_, double fps) {
  fd = fd_;
  frameWidth = width_;
  frameHeight = height_;
  width = width_ & ~1;
  height = height_ & ~1;
  installLog();
  const FfmpegFormat& f = formatRow(formatId);
  if (width < 2 || height < 2)
    throw std::runtime_error("a video needs frames of at least 2x2 pixels");
  if (!(fps > 0) || !std::isfinite(fps))
    throw std::runtime_error("the frame rate must be a positive number");
  if (const std::string why = unavailable(formatId); !why.empty()) throw std::runtime_error(why);
  const AVCodec* encoder = avcodec_find_encoder_by_name(f.encoder);

  int r = avformat_alloc_output_context2(&format, nullptr, f.container, nullptr);
  if (r < 0 || !format) fail(std::string("no ") + f.container + " muxer", r);
  stream = avformat_new_stream(format, nullptr);
  codec = avcodec_alloc_context3(encoder);
  frame = av_frame_alloc();
  packet = av_packet_alloc();
  if (!stream || !codec || !frame || !packet) fail("out of memory", AVERROR(ENOMEM));

  // The rate as a fraction (120 → 120/1, 29.97 → 2997/100), so frame i is at exactly i / rate.
  const AVRational rate = av_d2q(fps, 100000);
  codec->width = width;
  codec->height = height;
  codec->pix_fmt = AV_PIX_FMT_YUV420P;
  codec->time_base = av_inv_q(rate);
  codec->framerate = rate;
  codec->gop_size = std::max(1, static_cast<int>(std::lround(2 * fps)));
  codec->sample_aspect_ratio = {1, 1};
  codec->color_range = AVCOL_RANGE_MPEG;
  codec->colorspace = AVCOL_SPC_BT709;
  codec->color_primaries = AVCOL_PRI_BT709;
  codec->color_trc = AVCOL_TRC_BT709;
  if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* options = nullptr;
  av_dict_parse_string(&options, f.options, "=", ":", 0);
  r = avcodec_open2(codec, encoder, &options);
  av_dict_free(&options);
  if (r < 0) fail(std::string("cannot open the ") + f.encoder + " encoder", r);
  r = avcodec_parameters_from_context(stream->codecpar, codec);
  if (r < 0) fail("cannot set up the stream", r);
  stream->time_base = codec->time_base;
  stream->avg_frame_rate = rate;  // WebM writes it as each frame's default duration
  stream->sample_aspect_ratio = codec->sample_aspect_ratio;

  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  io = openCursor(fd, true);
  if (!io) fail("out of memory", AVERROR(ENOMEM));
  format->pb = io;
  format->flags |= AVFMT_FLAG_CUSTOM_IO;
  format->opaque = &fd;
  format->io_open = openAgain;
  format->io_close2 = closeAgain;
  AVDictionary* muxer = nullptr;
  // The index before the frames: browsers start playing before the whole file has arrived.
  if (formatId == TRAJEX_FFMPEG_MP4 && regular) av_dict_set(&muxer, "movflags", "+faststart", 0);
  r = avformat_write_header(format, &muxer);
  av_dict_free(&muxer);
  if (r < 0) fail("cannot start the video", r);

  frame->format = AV_PIX_FMT_YUV420P;
  frame->width = width;
  frame->height = height;
  frame->color_range = codec->color_range;
  frame->colorspace = codec->colorspace;
  frame->color_primaries = codec->color_primaries;
  frame->color_trc = codec->color_trc;
  r = av_frame_get_buffer(frame, 0);
  if (r < 0) fail("out of memory", r);
}

void TrajexFfmpegVideo::add(const std::uint8_t* pixels, int w, int h, int components) {
  if (w != frameWidth || h != frameHeight || (components != 3 && components != 4))
    throw std::runtime_error("video frames must all be the same 8-bit RGB size");
  if (finished) throw std::logic_error("a frame after the end of the video");
  const AVPixelFormat source = components == 4 ? AV_PIX_FMT_RGBA : AV_PIX_FMT_RGB24;
  if (!scale || scaleFormat != source) {
    sws_freeContext(scale);
    // The same size in and out: libswscale only converts (and averages chroma over 2x2).
    scale = sws_getContext(width, height, source, width, height, AV_PIX_FMT_YUV420P,
                           SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
    if (!scale) throw std::runtime_error("libswscale refused the conversion");
    // Full-range RGB in, BT.709 studio-range Y'CbCr out, as the stream is tagged.
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(scale, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    scaleFormat = source;
  }
  int r = av_frame_make_writable(frame);
  if (r < 0) fail("out of memory", r);
  // The rows go bottom up: start at the top row and step backwards. An odd height leaves the
  // bottom row out, an odd width the last column.
  const int stride = frameWidth * components;
  const std::uint8_t* const planes[1] = {pixels +
                                         static_cast<std::ptrdiff_t>(frameHeight - 1) * stride};
  const int strides[1] = {-stride};
  sws_scale(scale, planes, strides, 0, height, frame->data, frame->linesize);
  frame->pts = next++;
  encode(frame);
}

void TrajexFfmpegVideo::finish() {
  if (finished) return;
  finished = true;
  encode(nullptr);  // the frames the encoder still holds (B-frames, look-ahead)
  const int r = av_write_trailer(format);
  if (r < 0) fail("cannot finish the video", r);
}

namespace {

void setError(const char* text, char* error, int size) {
  if (!error || size <= 0) return;
  std::strncpy(error, text, static_cast<std::size_t>(size) - 1);
  error[size - 1] = 0;
}

// Runs `f`, turning an exception into 0 and its message.
template <class F>
int guarded(F&& f, char* error, int size) {
  try {
    f();
    return 1;
  } catch (const std::exception& e) {
    setError(e.what(), error, size);
  } catch (...) {
    setError("unexpected failure in the FFmpeg video module", error, size);
  }
  return 0;
}

int apiAvailable(int format, char* error, int size) {
  std::string why;
  const int ok = guarded([&] { why = unavailable(format); }, error, size);
  if (ok && !why.empty()) setError(why.c_str(), error, size);
  return ok && why.empty();
}

TrajexFfmpegVideo* apiOpen(int fd, int format, int width, int height, double fps, char* error,
                           int size) {
  TrajexFfmpegVideo* video = nullptr;
  guarded(
      [&] {
        auto made = std::make_unique<TrajexFfmpegVideo>();
        made->open(fd, format, width, height, fps);
        video = made.release();
      },
      error, size);
  return video;
}

int apiAdd(TrajexFfmpegVideo* video, const unsigned char* pixels, int width, int height,
           int components, char* error, int size) {
  return guarded([&] { video->add(pixels, width, height, components); }, error, size);
}

int apiFinish(TrajexFfmpegVideo* video, char* error, int size) {
  return guarded([&] { video->finish(); }, error, size);
}

void apiClose(TrajexFfmpegVideo* video) {
  delete video;
}

constexpr TrajexFfmpegVideoApi kApi = {
    TRAJEX_FFMPEG_VIDEO_ABI, apiAvailable, apiOpen, apiAdd, apiFinish, apiClose};

}  // namespace

extern "C" __attribute__((visibility("default"))) const TrajexFfmpegVideoApi*
trajex_ffmpeg_video_api(void) {
  return &kApi;
}
