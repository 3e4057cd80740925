#pragma once

// An image in memory: a shared handle to a VTK image, so that trajex::vis's public headers name
// VTK types only by forward declaration (code that draws or compares images includes VTK where
// it uses it; code that only passes images around does not).

class vtkImageData;

namespace trajex::vis {

class Image {
 public:
  Image() = default;
  // Shares `image` (adds a reference; VTK objects are reference counted).
  explicit Image(vtkImageData* image);
  Image(const Image& other);
  Image& operator=(const Image& other);
  Image(Image&& other) noexcept;
  Image& operator=(Image&& other) noexcept;
  ~Image();

  vtkImageData* get() const { return image_; }
  vtkImageData* operator->() const { return image_; }
  // For the trajex::vis functions and VTK calls that take the image.
  operator vtkImageData*() const { return image_; }
  int width() const;
  int height() const;

 private:
  vtkImageData* image_ = nullptr;
};

}  // namespace trajex::vis
