#pragma once

// Comparing renders with baseline images, and the checks render tests make of an image.

#include <array>
#include <string>

#include "trajex/vis/image.h"

namespace trajex::vis {

// vtkImageDifference's thresholded error allowed between a render and its baseline, in the C++
// render tests and in `trajex render|plot --compare`. Mesa's llvmpipe renders the same pixels run
// after run; the tolerance covers driver updates that move an edge by a pixel, while another
// frame of the walk lies far above it.
inline constexpr double kRenderTolerance = 1.0;
// Grey variance below which a render counts as blank (a cleared window, a camera looking at
// nothing); the baselines lie between 600 (one skeleton over the grid) and 4300.
inline constexpr double kBlankGreyVariance = 20.0;

struct ImageComparison {
  bool sameSize = false;
  // vtkImageDifference's thresholded error: the summed per-pixel colour difference beyond its
  // small per-channel threshold, after its search of neighbouring pixels, divided by the pixel
  // count (0 for identical images).
  double error = 0;
  Image difference;
};
ImageComparison compareImages(vtkImageData* actual, vtkImageData* baseline);

// Variance of the grey level over all pixels: about 0 for a blank image.
double greyVariance(vtkImageData* image);
// RGB at pixel (x, y), origin at the bottom left; 0..255.
std::array<int, 3> pixel(vtkImageData* image, int x, int y);

}  // namespace trajex::vis
