#pragma once

// Rendering views to images without a window on screen, and writing them: PNG (atomically, as
// every trajex output), PNG sequences and video (Ogg Theora, MP4 with H.264, WebM with VP9).

#include <memory>
#include <string>

#include "trajex/vis/image.h"

class vtkRenderer;
class vtkRenderWindow;

namespace trajex::vis {

// An offscreen render window of a fixed size. Needs an X server (requireDisplay is called).
class OffscreenWindow {
 public:
  OffscreenWindow(int width, int height);
  ~OffscreenWindow();
  OffscreenWindow(const OffscreenWindow&) = delete;
  OffscreenWindow& operator=(const OffscreenWindow&) = delete;

  vtkRenderWindow* window() const;
  int width() const;
  int height() const;
  double aspect() const { return static_cast<double>(width()) / height(); }
  // Shows `renderer` over the whole window, replacing what was shown.
  void show(vtkRenderer* renderer);
  void render();
  // Renders and reads the frame back (RGB, 8 bits, origin at the bottom left as VTK has it).
  Image capture();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "1280x720" → width, height; throws core::InputError naming the expected form.
std::pair<int, int> parseSize(const std::string& text);

// Writes a PNG through a temporary file renamed into place.
void writePng(const std::string& path, vtkImageData* image);
Image readPng(const std::string& path);

// A video written frame by frame to a temporary file, renamed into place by finish();
// destroyed unfinished, it leaves nothing behind. The format is the path's extension: .ogv
// (Ogg Theora), .mp4 (H.264) or .webm (VP9); see ffmpeg_encoder.h for the last two, and what
// happens to odd frame sizes there. Every frame must have the first frame's size.
class VideoWriter {
 public:
  // Whether a video can be written to `path`, before anything is rendered: core::InputError
  // naming `option` for an extension no video format has, or an encoder this system lacks.
  static void check(const std::string& path, const std::string& option);
  // Throws core::InputError for another extension, or when this FFmpeg lacks the encoder.
  VideoWriter(const std::string& path, double fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void add(vtkImageData* frame);
  void finish();
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace trajex::vis
