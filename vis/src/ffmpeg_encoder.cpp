#include "ffmpeg_encoder.h"

#include <dlfcn.h>
#include <unistd.h>
#include <vtkImageData.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "ffmpeg_video.h"
#include "trajex/core/error.h"

namespace trajex::vis {

namespace {

namespace fs = std::filesystem;

// The module loaded once per process, or why it could not be.
struct Module {
  const TrajexFfmpegVideoApi* api = nullptr;
  std::string error;
};

std::vector<std::string> moduleCandidates() {
  if (const char* path = std::getenv("TRAJEX_FFMPEG_MODULE"); path && *path) return {path};
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((program.parent_path() / TRAJEX_FFMPEG_MODULE_FROM_BINDIR).string());
  out.push_back(TRAJEX_FFMPEG_MODULE_BUILT);
  return out;
}

const Module& module() {
  static Module m;
  static std::once_flag once;
  std::call_once(once, [] {
    std::string tried;
    for (const std::string& path : moduleCandidates()) {
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        tried += std::string(tried.empty() ? "" : "; ") + ::dlerror();
        continue;
      }
      using Entry = const TrajexFfmpegVideoApi* (*)();
      const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "trajex_ffmpeg_video_api"));
      const TrajexFfmpegVideoApi* api = entry ? entry() : nullptr;
      if (!api || api->abi != TRAJEX_FFMPEG_VIDEO_ABI) {
        tried += std::string(tried.empty() ? "" : "; ") + path + ": not this trajex's module";
        ::dlclose(handle);
        continue;
      }
      m.api = api;  // kept loaded for the life of the process
      return;
    }
    m.error = "cannot load trajex's FFmpeg video module (" + tried +
              "); install trajex with it, or set TRAJEX_FFMPEG_MODULE to its path";
  });
  return m;
}

int formatId(core::io::WriterFormat format) {
  switch (format) {
    case core::io::WriterFormat::Mp4:
      return TRAJEX_FFMPEG_MP4;
    case core::io::WriterFormat::Webm:
      return TRAJEX_FFMPEG_WEBM;
    default:
      throw std::logic_error("FfmpegEncoder writes MP4 and WebM only");
  }
}

}  // namespace

void FfmpegEncoder::checkAvailable(core::io::WriterFormat format, const std::string& where) {
  const Module& m = module();
  if (!m.api) throw core::InputError(where, 0, m.error);
  char error[1024] = {};
  if (!m.api->available(formatId(format), error, sizeof error))
    throw core::InputError(where, 0, error);
}

FfmpegEncoder::FfmpegEncoder(int fd, core::io::WriterFormat format, int width, int height,
                             double fps) {
  const Module& m = module();
  if (!m.api) throw std::runtime_error(m.error);
  char error[1024] = {};
  video_ = m.api->open(fd, formatId(format), width, height, fps, error, sizeof error);
  if (!video_) throw std::runtime_error(error);
}

FfmpegEncoder::~FfmpegEncoder() {
  if (video_) module().api->close(video_);
}

void FfmpegEncoder::add(vtkImageData* frame) {
  int d[3];
  frame->GetDimensions(d);
  if (frame->GetScalarType() != VTK_UNSIGNED_CHAR)
    throw std::runtime_error("video frames must be 8-bit RGB");
  char error[1024] = {};
  if (!module().api->add(video_, static_cast<const unsigned char*>(frame->GetScalarPointer()), d[0],
                         d[1], frame->GetNumberOfScalarComponents(), error, sizeof error))
    throw std::runtime_error(error);
}

void FfmpegEncoder::finish() {
  char error[1024] = {};
  if (!module().api->finish(video_, error, sizeof error)) throw std::runtime_error(error);
}

}  // namespace trajex::vis
