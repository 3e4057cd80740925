#include "trajex/vis/offscreen.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "ffmpeg_encoder.h"
#include "theora_encoder.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/formats.h"
#include "trajex/vis/display.h"

namespace trajex::vis {

struct OffscreenWindow::Impl {
  vtkNew<vtkRenderWindow> window;
  int width = 0, height = 0;
};

OffscreenWindow::OffscreenWindow(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw core::InputError("image size must be between 16x16 and 8192x8192");
  requireDisplay("trajex render ...");
  impl_->width = width;
  impl_->height = height;
  impl_->window->SetOffScreenRendering(1);
  impl_->window->SetSize(width, height);
  impl_->window->SetMultiSamples(0);  // identical pixels from run to run for the image tests
  impl_->window->SetAlphaBitPlanes(1);
}

OffscreenWindow::~OffscreenWindow() = default;

vtkRenderWindow* OffscreenWindow::window() const {
  return impl_->window;
}
int OffscreenWindow::width() const {
  return impl_->width;
}
int OffscreenWindow::height() const {
  return impl_->height;
}

void OffscreenWindow::show(vtkRenderer* renderer) {
  vtkRendererCollection* shown = impl_->window->GetRenderers();
  while (shown->GetNumberOfItems() > 0) impl_->window->RemoveRenderer(shown->GetFirstRenderer());
  renderer->SetViewport(0, 0, 1, 1);
  impl_->window->AddRenderer(renderer);
}

void OffscreenWindow::render() {
  impl_->window->Render();
}

Image OffscreenWindow::capture() {
  impl_->window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(impl_->window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  // The filter's output outlives the filter: no copy.
  return Image(grab->GetOutput());
}

std::pair<int, int> parseSize(const std::string& text) {
  const auto x = text.find('x');
  try {
    if (x == std::string::npos) throw core::InputError("no x");
    std::size_t used = 0;
    const int w = std::stoi(text.substr(0, x), &used);
    if (used != x) throw core::InputError("width");
    const std::string rest = text.substr(x + 1);
    const int h = std::stoi(rest, &used);
    if (used != rest.size()) throw core::InputError("height");
    if (w < 16 || h < 16 || w > 8192 || h > 8192) throw core::InputError("range");
    return {w, h};
  } catch (const std::exception&) {
    throw core::InputError(
        "expected a size WIDTHxHEIGHT between 16x16 and 8192x8192, e.g. "
        "1280x720, found '" +
        text + "'");
  }
}

void writePng(const std::string& path, vtkImageData* image) {
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* bytes = writer->GetResult();
  if (!bytes || bytes->GetNumberOfValues() == 0)
    throw core::InputError(path, 0, "could not encode the image as PNG");
  core::io::writeFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                             static_cast<std::size_t>(bytes->GetNumberOfValues())));
}

Image readPng(const std::string& path) {
  if (!std::filesystem::exists(path)) throw core::InputError(path, 0, "no such image");
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw core::InputError(path, 0, "not a PNG image");
  reader->SetFileName(path.c_str());
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return Image(image);
}

// Frames are encoded on a worker thread while the next one renders; they reach it as deep copies
// through a short queue, and only the worker touches the encoder.
struct VideoWriter::Impl {
  std::string path;
  core::io::WriterFormat format = core::io::WriterFormat::Ogv;
  std::unique_ptr<core::io::AtomicFile> file;  // refuses what may not be replaced, up front
  double fps = 30;
  std::unique_ptr<VideoEncoder> encoder;
  int frames = 0;

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<vtkSmartPointer<vtkImageData>> queue;
  bool closing = false, failed = false;
  std::string error;  // why the encoder failed
  std::thread worker;

  // The encoder of the output's format, for frames of the first frame's size.
  std::unique_ptr<VideoEncoder> makeEncoder(int width, int height) {
    if (format == core::io::WriterFormat::Ogv)
      return std::make_unique<TheoraEncoder>(file->stream(), width, height, fps);
    return std::make_unique<FfmpegEncoder>(file->descriptor(), format, width, height, fps);
  }
  void fail(const std::exception& e) {
    std::lock_guard lock(mutex);
    if (!failed) error = e.what();
    failed = true;
  }
  void encode() {
    for (;;) {
      vtkSmartPointer<vtkImageData> frame;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return !queue.empty() || closing; });
        if (queue.empty()) break;
        frame = queue.front();
        queue.pop_front();
      }
      changed.notify_all();
      try {
        if (!encoder) {
          int d[3];
          frame->GetDimensions(d);
          encoder = makeEncoder(d[0], d[1]);
        }
        encoder->add(frame);
      } catch (const std::exception& e) {
        fail(e);
      }
    }
    try {
      if (encoder && !failed) encoder->finish();
    } catch (const std::exception& e) {
      fail(e);
    }
  }
  void stop() {
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    changed.notify_all();
    if (worker.joinable()) worker.join();
  }
  [[noreturn]] void throwFailure() {
    throw core::InputError(path, 0,
                           "the video encoder failed" + (error.empty() ? "" : ": " + error));
  }
};

void VideoWriter::check(const std::string& path, const std::string& option) {
  const core::io::WriterFormat format =
      core::io::writerFor(path, core::io::OutputKind::Video, option).value;
  if (format != core::io::WriterFormat::Ogv) FfmpegEncoder::checkAvailable(format, option);
}

VideoWriter::VideoWriter(const std::string& path, double fps) : impl_(std::make_unique<Impl>()) {
  if (!(fps > 0)) throw core::InputError("the video frame rate must be positive");
  // A missing encoder is known before any frame is rendered.
  check(path, path);
  impl_->path = path;
  impl_->format = core::io::writerFor(path, core::io::OutputKind::Video, path).value;
  impl_->file = std::make_unique<core::io::AtomicFile>(path);
  impl_->fps = fps;
  impl_->worker = std::thread([this] { impl_->encode(); });
}

VideoWriter::~VideoWriter() {
  impl_->stop();  // an uncommitted AtomicFile then removes its temporary file
}

void VideoWriter::add(vtkImageData* frame) {
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(frame);
  std::unique_lock lock(impl_->mutex);
  impl_->changed.wait(lock, [&] { return impl_->queue.size() < 3 || impl_->failed; });
  if (impl_->failed) {
    lock.unlock();
    impl_->throwFailure();
  }
  impl_->queue.push_back(copy);
  ++impl_->frames;
  lock.unlock();
  impl_->changed.notify_all();
}

void VideoWriter::finish() {
  if (impl_->frames == 0) throw core::InputError("a video needs at least one frame");
  impl_->stop();
  if (impl_->failed) impl_->throwFailure();
  impl_->encoder.reset();
  impl_->file->commit();
}

int VideoWriter::frames() const {
  return impl_->frames;
}

}  // namespace trajex::vis
