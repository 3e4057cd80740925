#include "trajex/vis/image_compare.h"

#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkImageExtractComponents.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <stdexcept>

namespace trajex::vis {

namespace {
// vtkImageDifference takes RGB only (an RGBA input makes it report an error of 1000): a baseline
// saved with an alpha channel, by an image editor say, is compared by its colour.
vtkSmartPointer<vtkImageData> rgb(vtkImageData* image) {
  vtkSmartPointer<vtkImageData> out = image;
  if (image->GetNumberOfScalarComponents() <= 3) return out;
  vtkNew<vtkImageExtractComponents> extract;
  extract->SetInputData(image);
  extract->SetComponents(0, 1, 2);
  extract->Update();
  out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(extract->GetOutput());
  return out;
}
}  // namespace

ImageComparison compareImages(vtkImageData* actualImage, vtkImageData* baselineImage) {
  ImageComparison result;
  const vtkSmartPointer<vtkImageData> actual = rgb(actualImage), baseline = rgb(baselineImage);
  int a[3], b[3];
  actual->GetDimensions(a);
  baseline->GetDimensions(b);
  result.sameSize = a[0] == b[0] && a[1] == b[1];
  if (!result.sameSize) return result;
  vtkNew<vtkImageDifference> difference;
  difference->SetInputData(actual);
  difference->SetImageData(baseline);
  difference->Update();
  result.error = difference->GetThresholdedError();
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(difference->GetOutput());
  result.difference = Image(copy);
  return result;
}

std::array<int, 3> pixel(vtkImageData* image, int x, int y) {
  int d[3];
  image->GetDimensions(d);
  if (x < 0 || y < 0 || x >= d[0] || y >= d[1]) throw std::out_of_range("pixel outside the image");
  std::array<int, 3> rgb{};
  const int components = image->GetNumberOfScalarComponents();
  for (int c = 0; c < 3; ++c)
    rgb[c] =
        static_cast<int>(image->GetScalarComponentAsDouble(x, y, 0, std::min(c, components - 1)));
  return rgb;
}

double greyVariance(vtkImageData* image) {
  int d[3];
  image->GetDimensions(d);
  double sum = 0, squares = 0;
  const double n = static_cast<double>(d[0]) * d[1];
  for (int y = 0; y < d[1]; ++y)
    for (int x = 0; x < d[0]; ++x) {
      const auto p = pixel(image, x, y);
      const double g = (p[0] + p[1] + p[2]) / 3.0;
      sum += g;
      squares += g * g;
    }
  const double mean = sum / n;
  return squares / n - mean * mean;
}

}  // namespace trajex::vis
