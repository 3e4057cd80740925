#pragma once

// A VTK renderer on a native QWindow (see vtk_bridge.h), shown inside widgets through
// QWidget::createWindowContainer (vtk_view_widget.h). It paints and swaps on its own, without
// Qt's composition of the window it sits in.

#include <QImage>
#include <QWindow>
#include <memory>

#include "vtk_bridge.h"

class QOpenGLContext;

namespace trajex::gui {

class VtkWindow : public QWindow, private VtkBridge::Surface {
  Q_OBJECT
 public:
  explicit VtkWindow(bool interactive);
  ~VtkWindow() override;

  VtkBridge& vtk() { return vtk_; }
  // The frame as it is now (drawn afresh, not shown).
  QImage grabFramebuffer();

 protected:
  bool event(QEvent* event) override;
  void exposeEvent(QExposeEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override { vtk_.mousePress(event); }
  void mouseReleaseEvent(QMouseEvent* event) override { vtk_.mouseRelease(event); }
  void mouseMoveEvent(QMouseEvent* event) override { vtk_.mouseMove(event); }
  void wheelEvent(QWheelEvent* event) override { vtk_.wheel(event); }
  void mouseDoubleClickEvent(QMouseEvent* event) override { vtk_.mouseDoubleClick(event); }

 private:
  QOpenGLContext* glContext() const override { return context_.get(); }
  void makeGlCurrent() override;
  void schedulePaint() override;
  double pixelRatio() const override { return devicePixelRatio(); }
  int logicalHeight() const override { return height(); }
  // Makes the context current on this window, creating it and VTK's state the first time.
  bool begin();
  void paintNow();

  std::unique_ptr<QOpenGLContext> context_;
  VtkBridge vtk_;
  bool initialized_ = false;
  bool paintPending_ = false;
};

}  // namespace trajex::gui
