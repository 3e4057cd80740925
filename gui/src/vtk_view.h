#pragma once

// A VTK renderer on a QOpenGLWidget (see vtk_bridge.h), composed by Qt with the rest of its
// window like any widget: the views' surface with `trajex-gui --widget-views`.

#include <QOpenGLWidget>

#include "vtk_bridge.h"

namespace trajex::gui {

class VtkView : public QOpenGLWidget, private VtkBridge::Surface {
  Q_OBJECT
 public:
  explicit VtkView(bool interactive, QWidget* parent = nullptr);
  ~VtkView() override;

  VtkBridge& vtk() { return vtk_; }

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* event) override { vtk_.mousePress(event); }
  void mouseReleaseEvent(QMouseEvent* event) override { vtk_.mouseRelease(event); }
  void mouseMoveEvent(QMouseEvent* event) override { vtk_.mouseMove(event); }
  void wheelEvent(QWheelEvent* event) override { vtk_.wheel(event); }
  // A widget gets the second press of a double click as this event alone.
  void mouseDoubleClickEvent(QMouseEvent* event) override {
    vtk_.mousePress(event);
    vtk_.mouseDoubleClick(event);
  }

 private:
  QOpenGLContext* glContext() const override { return context(); }
  void makeGlCurrent() override { makeCurrent(); }
  void schedulePaint() override { update(); }
  double pixelRatio() const override { return devicePixelRatioF(); }
  int logicalHeight() const override { return height(); }

  VtkBridge vtk_;
};

}  // namespace trajex::gui
