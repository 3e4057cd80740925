#pragma once

// An Ogg Theora encoder on libtheora and libogg directly. VTK's vtkOggTheoraWriter leaves
// libtheora at its slowest speed level, where encoding a 1280x720 frame takes about twice as
// long as rendering it; at the fastest level (what live encoders use) the quality setting still
// decides the picture, only the motion search is shallower.

#include <ostream>
#include <vector>

#include "video_encoder.h"

namespace trajex::vis {

class TheoraEncoder : public VideoEncoder {
 public:
  // Frames must all be width x height RGB (VTK's bottom-up rows). The stream goes to `out`
  // (an AtomicFile's, so the video appears whole or not at all), which must outlive the encoder.
  TheoraEncoder(std::ostream& out, int width, int height, double fps);
  ~TheoraEncoder() override;
  TheoraEncoder(const TheoraEncoder&) = delete;
  TheoraEncoder& operator=(const TheoraEncoder&) = delete;
  void add(vtkImageData* frame) override;  // std::runtime_error on a size change or write error
  void finish() override;

 private:
  void submit(bool last);
  void writePages(bool flush);

  std::ostream& out_;
  struct State;
  State* state_ = nullptr;
  int width_, height_, frameWidth_, frameHeight_;
  std::vector<unsigned char> y_, cb_, cr_;
  bool pending_ = false;  // a converted frame waits: the last one is marked as the stream's end
};

}  // namespace trajex::vis
