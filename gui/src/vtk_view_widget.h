#pragma once

// The widget the main window lays out for every VTK view (the 3D view and the plots), drawn on
// one of two surfaces:
// - NativeWindow (the default): a VtkWindow in a window container. It is swapped straight to
//   the screen, and the main window stays a plain raster window.
// - Widget: a VtkView, a QOpenGLWidget. Qt draws its frame into a texture and composes the
//   whole main window from textures whenever anything in it repaints: two more passes over
//   every pixel of the window. With Mesa's software rasterizer (Xvfb, remote desktops,
//   machines without a GPU driver) that costs about 12 ms per frame at 1280x720 and some
//   60 ms for a whole 1800x1100 main window, so playback stays far below 60 frames per second.
//   Kept for platforms where native child windows misbehave.

#include <QImage>
#include <QWidget>

#include "vtk_bridge.h"

class QWindow;

namespace trajex::gui {

class VtkView;
class VtkWindow;

enum class VtkSurface { NativeWindow, Widget };

class VtkViewWidget : public QWidget {
  Q_OBJECT
 public:
  VtkViewWidget(bool interactive, VtkSurface surface, QWidget* parent = nullptr);

  VtkBridge& vtk();
  void setRenderer(vtkRenderer* renderer) { vtk().setRenderer(renderer); }
  // Renders soon (the scene changed); several requests before the paint give one frame.
  void requestPaint();
  // The view's frame as it is now.
  QImage grabFramebuffer();
  int framesPainted() { return vtk().framesPainted(); }
  double lastRenderMs() { return vtk().lastRenderMs(); }
  // Where mouse input for the view arrives: the native window, or else the GL widget.
  QWindow* nativeWindow() const;
  QWidget* glWidget() const;

 private:
  VtkView* view_ = nullptr;
  VtkWindow* window_ = nullptr;  // owned by its container
};

}  // namespace trajex::gui
