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
#include <algorithm>
#include <cmath>
#include <vector>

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
      requestRender();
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
      if (!inPaint_) requestRender();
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
  requestRender();
}

void VtkBridge::setPlayhead(std::function<std::optional<Playhead>()> where) {
  playhead_ = std::move(where);
  requestPlayhead();
}

void VtkBridge::requestRender() {
  needsRender_ = true;
  surface_.schedulePaint();
}

void VtkBridge::requestPlayhead() {
  surface_.schedulePaint();
}

void VtkBridge::warmUp(vtkSmartPointer<vtkRenderer> renderer, bool drawsPixels) {
  warmUp_ = std::move(renderer);
  warmUpDrawsPixels_ = drawsPixels;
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
  needsRender_ = true;
}

namespace {

// Clears `rect` (x, y, width, height in framebuffer pixels; the whole framebuffer if empty) in
// the colour channels `mask` selects, leaving the GL state as it was.
void clearRect(QOpenGLFunctions* gl, const GLint* rect, const GLboolean* mask,
               const GLfloat* rgba) {
  GLboolean oldMask[4];
  gl->glGetBooleanv(GL_COLOR_WRITEMASK, oldMask);
  GLfloat oldClear[4];
  gl->glGetFloatv(GL_COLOR_CLEAR_VALUE, oldClear);
  const GLboolean scissored = gl->glIsEnabled(GL_SCISSOR_TEST);
  GLint oldBox[4];
  gl->glGetIntegerv(GL_SCISSOR_BOX, oldBox);
  if (rect) {
    gl->glEnable(GL_SCISSOR_TEST);
    gl->glScissor(rect[0], rect[1], rect[2], rect[3]);
  } else {
    gl->glDisable(GL_SCISSOR_TEST);
  }
  gl->glColorMask(mask[0], mask[1], mask[2], mask[3]);
  gl->glClearColor(rgba[0], rgba[1], rgba[2], rgba[3]);
  gl->glClear(GL_COLOR_BUFFER_BIT);
  gl->glColorMask(oldMask[0], oldMask[1], oldMask[2], oldMask[3]);
  gl->glClearColor(oldClear[0], oldClear[1], oldClear[2], oldClear[3]);
  gl->glScissor(oldBox[0], oldBox[1], oldBox[2], oldBox[3]);
  if (scissored)
    gl->glEnable(GL_SCISSOR_TEST);
  else
    gl->glDisable(GL_SCISSOR_TEST);
}

}  // namespace

void VtkBridge::paint() {
  inPaint_ = true;
  QElapsedTimer timer;
  timer.start();
  // Qt and VTK share the context: VTK's cached GL state is reset to what Qt left and restored
  // afterwards so neither sees the other's changes.
  vtkOpenGLState* state = window_->GetState();
  state->Reset();
  state->Push();
  if (warmUp_ && !needsRender_ && framesRendered_ > 0) {
    // Rendered alone and without erasing, so VTK's framebuffer keeps the last frame, which is
    // shown again below; its props draw nothing, so what the view shows does not change.
    vtkRendererCollection* shown = window_->GetRenderers();
    std::vector<vtkSmartPointer<vtkRenderer>> kept;
    for (shown->InitTraversal(); vtkRenderer* r = shown->GetNextItem();) kept.emplace_back(r);
    for (auto& r : kept) window_->RemoveRenderer(r);
    warmUp_->SetErase(false);
    window_->AddRenderer(warmUp_);
    window_->Render();
    window_->RemoveRenderer(warmUp_);
    if (warmUpDrawsPixels_) {
      // What it drew is drawn over: by the view's own scene, or in an empty view by a renderer
      // that only erases.
      if (kept.empty()) {
        auto blank = vtkSmartPointer<vtkRenderer>::New();
        window_->AddRenderer(blank);
        window_->Render();
        window_->RemoveRenderer(blank);
      } else {
        needsRender_ = true;
      }
    }
    for (auto& r : kept) window_->AddRenderer(r);
    warmUp_ = nullptr;
  }
  if (needsRender_) {
    window_->Render();
    needsRender_ = false;
    ++framesRendered_;
  } else {
    window_->BlitDisplayFramebuffer();  // the frame rendered last, still in VTK's framebuffer
  }
  state->Pop();
  drawPlayhead();
  // Translucent drawing (the plots' bands, the ghosts) leaves alpha below 1 in the target
  // framebuffer, and Qt would then blend the view with what lies behind the window: make the
  // frame opaque. A target without alpha (the native windows) needs nothing; the masked clear
  // is a pass over every pixel with a software rasterizer.
  if (surface_.glContext()->format().alphaBufferSize() > 0) {
    const GLboolean alphaOnly[4] = {GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE};
    const GLfloat opaque[4] = {0, 0, 0, 1};
    clearRect(surface_.glContext()->functions(), nullptr, alphaOnly, opaque);
  }
  lastRenderMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  ++framesPainted_;
  inPaint_ = false;
  emit painted();
}

void VtkBridge::drawPlayhead() {
  const std::optional<Playhead> p = playhead_ ? playhead_() : std::nullopt;
  if (!p || !std::isfinite(p->x) || !std::isfinite(p->y0) || !std::isfinite(p->y1)) return;
  // A 1.5-point line, as the charts draw theirs; a scissored clear is the cheapest way to fill
  // a rectangle.
  const int width = std::max(1, static_cast<int>(std::lround(1.5 * surface_.pixelRatio())));
  const GLint rect[4] = {static_cast<GLint>(std::lround(p->x - 0.5 * width)),
                         static_cast<GLint>(std::lround(std::min(p->y0, p->y1))), width,
                         static_cast<GLint>(std::lround(std::abs(p->y1 - p->y0)))};
  const GLboolean all[4] = {GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE};
  const GLfloat dark[4] = {0.1f, 0.1f, 0.1f, 1.0f};
  clearRect(surface_.glContext()->functions(), rect, all, dark);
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

void VtkBridge::forwardButton(QMouseEvent* event, bool pressed) {
  switch (event->button()) {
    case Qt::LeftButton:
      forward(event,
              pressed ? vtkCommand::LeftButtonPressEvent : vtkCommand::LeftButtonReleaseEvent);
      break;
    case Qt::MiddleButton:
      forward(event,
              pressed ? vtkCommand::MiddleButtonPressEvent : vtkCommand::MiddleButtonReleaseEvent);
      break;
    case Qt::RightButton:
      forward(event,
              pressed ? vtkCommand::RightButtonPressEvent : vtkCommand::RightButtonReleaseEvent);
      break;
    default:
      break;
  }
}

void VtkBridge::mousePress(QMouseEvent* event) {
  pressedAt_ = event->position().toPoint();
  lastAt_ = event->position();
  moved_ = false;
  const double dpr = surface_.pixelRatio();
  if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier)) {
    dragging_ = true;
    emit dragStarted(event->position().x() * dpr, displayY(event->position().y()));
    return;
  }
  if (interactive_) forwardButton(event, true);
}

void VtkBridge::mouseRelease(QMouseEvent* event) {
  const double dpr = surface_.pixelRatio();
  if (dragging_ && event->button() == Qt::LeftButton) {
    dragging_ = false;
    emit dragFinished(event->position().x() * dpr, displayY(event->position().y()));
    return;
  }
  if (interactive_) forwardButton(event, false);
  const bool click = !moved_ && (event->position().toPoint() - pressedAt_).manhattanLength() <= 4;
  if (event->button() == Qt::LeftButton && click)
    emit clicked(event->position().x() * dpr, displayY(event->position().y()));
  if (!interactive_ && event->button() == Qt::RightButton && click)
    emit menuRequested(event->globalPosition().toPoint());
}

void VtkBridge::mouseMove(QMouseEvent* event) {
  const double dpr = surface_.pixelRatio();
  if (dragging_) {
    emit dragged(event->position().x() * dpr, displayY(event->position().y()));
    return;
  }
  if (interactive_) {
    forward(event, vtkCommand::MouseMoveEvent);
    return;
  }
  if ((event->position().toPoint() - pressedAt_).manhattanLength() > 4) moved_ = true;
  const QPointF delta = event->position() - lastAt_;
  lastAt_ = event->position();
  const bool pan =
      (event->buttons() & Qt::MiddleButton) ||
      ((event->buttons() & Qt::LeftButton) && (event->modifiers() & Qt::ShiftModifier));
  if (pan)
    emit panned(delta.x() * dpr, -delta.y() * dpr);
  else if ((event->buttons() & Qt::LeftButton) && moved_)
    emit scrubbed(event->position().x() * dpr, displayY(event->position().y()));
}

void VtkBridge::mouseDoubleClick(QMouseEvent* event) {
  if (!interactive_ && event->button() == Qt::LeftButton)
    emit doubleClicked(event->position().x() * surface_.pixelRatio(),
                       displayY(event->position().y()));
}

void VtkBridge::wheel(QWheelEvent* event) {
  const double dpr = surface_.pixelRatio();
  if (!interactive_) {
    emit wheeled(event->position().x() * dpr, displayY(event->position().y()),
                 event->angleDelta().y() / 120.0, event->modifiers());
    return;
  }
  const QPointF p = event->position();
  interactor_->SetEventInformationFlipY(static_cast<int>(p.x() * dpr),
                                        static_cast<int>(p.y() * dpr));
  interactor_->InvokeEvent(event->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent
                                                       : vtkCommand::MouseWheelBackwardEvent,
                           event);
}

}  // namespace trajex::gui
