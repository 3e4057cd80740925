#pragma once

// One video stream being encoded: frames in, a finished stream out. Each format's encoder is a
// module of its own behind this interface (theora_encoder.h, ffmpeg_encoder.h); VideoWriter
// (offscreen.h) picks one by the output's extension and owns the file.

class vtkImageData;

namespace trajex::vis {

class VideoEncoder {
 public:
  virtual ~VideoEncoder() = default;
  // A frame of the size the encoder was made for: RGB or RGBA, 8 bits, VTK's bottom-up rows.
  // Throws std::runtime_error on a size change or when encoding or writing fails.
  virtual void add(vtkImageData* frame) = 0;
  // Flushes what the encoder holds back and ends the stream.
  virtual void finish() = 0;
};

}  // namespace trajex::vis
