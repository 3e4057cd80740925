#include "trajex/vis/image.h"

#include <vtkImageData.h>

#include <utility>

namespace trajex::vis {

Image::Image(vtkImageData* image) : image_(image) {
  if (image_) image_->Register(nullptr);
}

Image::Image(const Image& other) : Image(other.image_) {}

Image& Image::operator=(const Image& other) {
  if (this != &other) {
    Image copy(other);
    std::swap(image_, copy.image_);
  }
  return *this;
}

Image::Image(Image&& other) noexcept : image_(std::exchange(other.image_, nullptr)) {}

Image& Image::operator=(Image&& other) noexcept {
  if (this != &other) {
    if (image_) image_->UnRegister(nullptr);
    image_ = std::exchange(other.image_, nullptr);
  }
  return *this;
}

Image::~Image() {
  if (image_) image_->UnRegister(nullptr);
}

int Image::width() const {
  return image_ ? image_->GetDimensions()[0] : 0;
}
int Image::height() const {
  return image_ ? image_->GetDimensions()[1] : 0;
}

}  // namespace trajex::vis
