#include "vtk_bridge.h"

#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>

#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QWheelEvent>

namespace trajex::gui {

VtkBridge::VtkBridge(Surface& surface, bool interactive, QObject* parent)
    : QObject(parent),
      surface_(surface),
      interactive_(interactive),
      window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      interactor_(vtkSmartPointer<vtkGenericRenderWindowInteractor>::New()) {
  interactor_->SetRenderWindow(window_);
  if (interactive_) {
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    interactor_->SetInteractorStyle(style);
  } else {
    interactor_->SetInteractorStyle(nullptr);
  }
  // VTK must not render outside a paint (the surface's context and framebuffer are current
  // only there): the interactor asks for a repaint instead.
  interactor_->EnableRenderOff();
  interactor_->AddObserver(vtkCommand::RenderEvent, this, &VtkBridge::onWindowEvent);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &VtkBridge::onWindowEvent);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &VtkBridge::onWindowEvent);
  window_->AddObserver(vtkCommand::WindowFrameEvent, this, &VtkBridge::onWindowEvent);
}

VtkBridge::~VtkBridge() = default;

void VtkBridge::onWindowEvent(vtkObject*, unsigned long event, void* callData) {
  switch (event) {
    case vtkCommand::RenderEvent:
      surface_.schedulePaint();
      break;
    case vtkCommand::WindowMakeCurrentEvent:
      // Inside a paint the context is current and the target framebuffer bound; making it
      // current again would rebind that framebuffer under VTK's feet.
      if (QOpenGLContext::currentContext() != surface_.glContext()) surface_.makeGlCurrent();
      break;
    case vtkCommand::WindowIsCurrentEvent:
      *static_cast<bool*>(callData) = QOpenGLContext::currentContext() == surface_.glContext();
      break;
    case vtkCommand::WindowFrameEvent:
      if (!inPaint_) surface_.schedulePaint();
      break;
  }
}

void VtkBridge::setRenderer(vtkRenderer* renderer) {
  vtkRendererCollection* shown = window_->GetRenderers();
  while (shown->GetNumberOfItems() > 0) window_->RemoveRenderer(shown->GetFirstRenderer());
  renderer_ = renderer;
  if (renderer) {
    renderer->SetViewport(0, 0, 1, 1);
    window_->AddRenderer(renderer);
  }
  surface_.schedulePaint();
}

vtkRenderer* VtkBridge::renderer() const {
  return renderer_;
}
vtkGenericOpenGLRenderWindow* VtkBridge::renderWindow() const {
  return window_;
}

void VtkBridge::initialize(int logicalWidth, int logicalHeight) {
  window_->SetOwnContext(false);
  window_->SetFrameBlitModeToBlitToCurrent();
  window_->SetIsCurrent(true);
  window_->SetIsDirect(true);
  window_->SetSupportsOpenGL(true);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->SetReadyForRendering(true);
  window_->SetMultiSamples(0);
  window_->OpenGLInitContext();
  interactor_->Initialize();
  resize(logicalWidth, logicalHeight);
}

void VtkBridge::resize(int logicalWidth, int logicalHeight) {
  const double dpr = surface_.pixelRatio();
  const int w = static_cast<int>(logicalWidth * dpr), h = static_cast<int>(logicalHeight * dpr);
  interactor_->UpdateSize(w, h);
  window_->SetSize(w, h);
}

void VtkBridge::render() {
  inPaint_ = true;
  QElapsedTimer timer;
  timer.start();
  // Qt and VTK share the context: VTK's cached GL state is reset to what Qt left and restored
  // afterwards so neither sees the other's changes.
  vtkOpenGLState* state = window_->GetState();
  state->Reset();
  state->Push();
  window_->Render();
  state->Pop();
  // Translucent drawing (the plots' bands, the ghosts) leaves alpha below 1 in the target
  // framebuffer, and Qt would then blend the view with what lies behind the window: make the
  // frame opaque.
  QOpenGLFunctions* gl = surface_.glContext()->functions();
  GLboolean mask[4];
  gl->glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  GLfloat clear[4];
  gl->glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
  gl->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  gl->glClearColor(0, 0, 0, 1);
  gl->glClear(GL_COLOR_BUFFER_BIT);
  gl->glColorMask(mask[0], mask[1], mask[2], mask[3]);
  gl->glClearColor(clear[0], clear[1], clear[2], clear[3]);
  lastRenderMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  ++framesPainted_;
  inPaint_ = false;
  emit painted();
}

void VtkBridge::release() {
  window_->Finalize();
}

double VtkBridge::displayY(double logicalY) const {
  return (surface_.logicalHeight() - logicalY) * surface_.pixelRatio();
}

void VtkBridge::forward(QMouseEvent* event, unsigned long vtkEvent) {
  const double dpr = surface_.pixelRatio();
  const QPointF p = event->position();
  interactor_->SetEventInformationFlipY(static_cast<int>(p.x() * dpr),
                                        static_cast<int>(p.y() * dpr),
                                        (event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                        (event->modifiers() & Qt::ShiftModifier) ? 1 : 0);
  interactor_->InvokeEvent(vtkEvent, event);
}

void VtkBridge::mousePress(QMouseEvent* event) {
  pressedAt_ = event->position().toPoint();
  const double dpr = surface_.pixelRatio();
  if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier)) {
    dragging_ = true;
    emit dragStarted(event->position().x() * dpr, displayY(event->position().y()));
    return;
  }
  if (!interactive_) return;
  switch (event->button()) {
    case Qt::LeftButton:
      forward(event, vtkCommand::LeftButtonPressEvent);
      break;
    case Qt::MiddleButton:
      forward(event, vtkCommand::MiddleButtonPressEvent);
      break;
    case Qt::RightButton:
      forward(event, vtkCommand::RightButtonPressEvent);
      break;
    default:
      break;
  }
}

void VtkBridge::mouseRelease(QMouseEvent* event) {
  const double dpr = surface_.pixelRatio();
  if (dragging_ && event->button() == Qt::LeftButton) {
    dragging_ = false;
    emit dragFinished(event->position().x() * dpr, displayY(event->position().y()));
    return;
  }
  if (interactive_) switch (event->button()) {
      case Qt::LeftButton:
        forward(event, vtkCommand::LeftButtonReleaseEvent);
        break;
      case Qt::MiddleButton:
        forward(event, vtkCommand::MiddleButtonReleaseEvent);
        break;
      case Qt::RightButton:
        forward(event, vtkCommand::RightButtonReleaseEvent);
        break;
      default:
        break;
    }
  if (event->button() == Qt::LeftButton &&
      (event->position().toPoint() - pressedAt_).manhattanLength() <= 4)
    emit clicked(event->position().x() * dpr, displayY(event->position().y()));
}

void VtkBridge::mouseMove(QMouseEvent* event) {
  if (dragging_) {
    emit dragged(event->position().x() * surface_.pixelRatio(), displayY(event->position().y()));
    return;
  }
  if (interactive_) forward(event, vtkCommand::MouseMoveEvent);
}

void VtkBridge::wheel(QWheelEvent* event) {
  if (!interactive_) return;
  const double dpr = surface_.pixelRatio();
  const QPointF p = event->position();
  interactor_->SetEventInformationFlipY(static_cast<int>(p.x() * dpr),
                                        static_cast<int>(p.y() * dpr));
  interactor_->InvokeEvent(event->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent
                                                       : vtkCommand::MouseWheelBackwardEvent,
                           event);
}

}  // namespace trajex::gui
