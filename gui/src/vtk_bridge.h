#pragma once

// VTK inside Qt6. Debian's VTK::GUISupportQt is built against Qt5 and cannot be linked here, so
// trajex embeds VTK itself: a vtkGenericOpenGLRenderWindow that owns no context of its own
// renders into a Qt OpenGL surface's context and blits its frame into that surface's
// framebuffer, and Qt's mouse events are forwarded to a vtkGenericRenderWindowInteractor.
//
// VtkBridge is the VTK half, shared by the two Qt surfaces it is shown on: VtkView, a
// QOpenGLWidget (the plots, which dock and float like any widget), and VtkWindow, a native
// QWindow (the 3D view, which must play at a high frame rate). The vis module's SceneView and
// ChartView renderers are shown unchanged on either.

#include <vtkSmartPointer.h>

#include <QObject>
#include <QPoint>

class QMouseEvent;
class QOpenGLContext;
class QWheelEvent;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;
class vtkRenderer;

namespace trajex::gui {

class VtkBridge : public QObject {
  Q_OBJECT
 public:
  // What the Qt side provides.
  class Surface {
   public:
    virtual QOpenGLContext* glContext() const = 0;
    virtual void makeGlCurrent() = 0;
    virtual void schedulePaint() = 0;  // paint soon, from the event loop
    virtual double pixelRatio() const = 0;
    virtual int logicalHeight() const = 0;

   protected:
    ~Surface() = default;
  };

  // Interactive views rotate, pan and zoom with the mouse (trackball camera); others only
  // report clicks (charts).
  VtkBridge(Surface& surface, bool interactive, QObject* parent = nullptr);
  ~VtkBridge() override;

  void setRenderer(vtkRenderer* renderer);  // shown over the whole view, replacing the last one
  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* renderWindow() const;

  // The surface's context must be current for these three, and for render() the framebuffer
  // the frame goes to must be bound.
  void initialize(int logicalWidth, int logicalHeight);
  void render();
  void release();  // frees VTK's GL resources before the context goes

  void resize(int logicalWidth, int logicalHeight);
  void mousePress(QMouseEvent* event);
  void mouseRelease(QMouseEvent* event);
  void mouseMove(QMouseEvent* event);
  void wheel(QWheelEvent* event);

  // Milliseconds the last paint spent in VTK's Render().
  double lastRenderMs() const { return lastRenderMs_; }
  int framesPainted() const { return framesPainted_; }

 signals:
  // A press and release without a drag, in VTK display pixels (origin bottom left).
  void clicked(double x, double y);
  // Ctrl + left-drag, in VTK display pixels: moves a handle instead of the camera.
  void dragStarted(double x, double y);
  void dragged(double x, double y);
  void dragFinished(double x, double y);
  void painted();

 private:
  void forward(QMouseEvent* event, unsigned long vtkEvent);
  void onWindowEvent(vtkObject* caller, unsigned long event, void* callData);
  double displayY(double logicalY) const;

  Surface& surface_;
  bool interactive_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  QPoint pressedAt_;
  bool inPaint_ = false;
  bool dragging_ = false;
  double lastRenderMs_ = 0;
  int framesPainted_ = 0;
};

}  // namespace trajex::gui
