#pragma once

// VTK inside Qt6. Debian's VTK::GUISupportQt is built against Qt5 and cannot be linked here, so
// trajex embeds VTK itself: a vtkGenericOpenGLRenderWindow that owns no context of its own
// renders into a Qt OpenGL surface's context and blits its frame into that surface's
// framebuffer, and Qt's mouse events are forwarded to a vtkGenericRenderWindowInteractor.
//
// VtkBridge is the VTK half, shared by the two Qt surfaces it is shown on: VtkWindow, a native
// QWindow that swaps to the screen on its own (the default), and VtkView, a QOpenGLWidget that
// Qt composes with its window (see vtk_view_widget.h for why the native one is the default).
// The vis module's SceneView and ChartView renderers are shown unchanged on either.

#include <vtkSmartPointer.h>

#include <QObject>
#include <QPoint>
#include <functional>
#include <optional>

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

  // A vertical line over the chart, in VTK display pixels: the plots' playhead. It is drawn
  // over the frame VTK last rendered, so moving it costs no render of the chart (which, with
  // Mesa's software rasterizer, takes longer than a frame of the 3D view).
  struct Playhead {
    double x, y0, y1;
  };
  // Asked at every paint, after the frame is rendered (the chart's layout is known then).
  void setPlayhead(std::function<std::optional<Playhead>()> where);

  // The scene changed: render it at the next paint.
  void requestRender();
  // Only the playhead moved: the next paint shows the last frame again with the playhead.
  void requestPlayhead();
  // The next paint also renders `renderer` over the last frame, in a paint of its own: the GL
  // programs its props need are compiled then, before a scene that needs them arrives, instead
  // of in that scene's first paint. Its props must draw nothing visible, unless `drawsPixels`:
  // then the view's own scene is rendered again over it in the same paint.
  void warmUp(vtkSmartPointer<vtkRenderer> renderer, bool drawsPixels = false);

  // The surface's context must be current for these three, and for paint() the framebuffer the
  // frame goes to must be bound. paint() renders if the scene changed since the last render,
  // else shows the frame rendered last; then draws the playhead.
  void initialize(int logicalWidth, int logicalHeight);
  void paint();
  void release();  // frees VTK's GL resources before the context goes

  void resize(int logicalWidth, int logicalHeight);
  void mousePress(QMouseEvent* event);
  void mouseRelease(QMouseEvent* event);
  void mouseMove(QMouseEvent* event);
  void wheel(QWheelEvent* event);
  void mouseDoubleClick(QMouseEvent* event);

  // Milliseconds the last paint spent in VTK's Render() (or showing the last frame again).
  double lastRenderMs() const { return lastRenderMs_; }
  int framesPainted() const { return framesPainted_; }
  int framesRendered() const { return framesRendered_; }

 signals:
  // A press and release without a drag, in VTK display pixels (origin bottom left).
  void clicked(double x, double y);
  // Ctrl + left-drag, in VTK display pixels: moves a handle instead of the camera.
  void dragStarted(double x, double y);
  void dragged(double x, double y);
  void dragFinished(double x, double y);
  // Views without VTK's interaction (the plots) report the rest of the mouse instead, in VTK
  // display pixels: a left drag (`scrubbed` at every move), a middle or Shift+left drag
  // (`panned` by each move), the wheel (`wheeled`, in steps of 15°, with the keys held), a
  // double click, and a right click (`menuRequested`, at a global position for a menu).
  void scrubbed(double x, double y);
  void panned(double dx, double dy);
  void wheeled(double x, double y, double steps, Qt::KeyboardModifiers modifiers);
  void doubleClicked(double x, double y);
  void menuRequested(QPoint globalPosition);
  void painted();

 private:
  void forward(QMouseEvent* event, unsigned long vtkEvent);
  void forwardButton(QMouseEvent* event, bool pressed);  // left, middle, right
  void onWindowEvent(vtkObject* caller, unsigned long event, void* callData);
  double displayY(double logicalY) const;
  void drawPlayhead();

  Surface& surface_;
  bool interactive_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkRenderer> warmUp_;
  bool warmUpDrawsPixels_ = false;
  QPoint pressedAt_;
  QPointF lastAt_;      // the last press or move, in logical pixels
  bool moved_ = false;  // beyond a click's few pixels since the press
  bool inPaint_ = false;
  bool dragging_ = false;
  bool needsRender_ = true;
  std::function<std::optional<Playhead>()> playhead_;
  double lastRenderMs_ = 0;
  int framesPainted_ = 0;
  int framesRendered_ = 0;
};

}  // namespace trajex::gui
