#include "vtk_window.h"

#include <QCoreApplication>
#include <QExposeEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QResizeEvent>

namespace trajex::gui {

VtkWindow::VtkWindow(bool interactive) : vtk_(*this, interactive) {
  setSurfaceType(QWindow::OpenGLSurface);
  // VTK renders into framebuffers of its own (with alpha) and blits the frame here: the window
  // itself needs no alpha, and without it a compositor cannot show it translucent.
  QSurfaceFormat format = QSurfaceFormat::defaultFormat();
  format.setAlphaBufferSize(0);
  setFormat(format);
}

VtkWindow::~VtkWindow() {
  if (initialized_ && context_->makeCurrent(this)) {
    vtk_.release();  // while the context still exists
    context_->doneCurrent();
  }
}

bool VtkWindow::begin() {
  if (!context_) {
    context_ = std::make_unique<QOpenGLContext>();
    context_->setFormat(requestedFormat());
    if (!context_->create()) return false;
  }
  if (!context_->makeCurrent(this)) return false;
  if (!initialized_) {
    vtk_.initialize(width(), height());
    initialized_ = true;
  }
  return true;
}

void VtkWindow::makeGlCurrent() {
  if (context_) context_->makeCurrent(this);
}

void VtkWindow::schedulePaint() {
  // Posted straight to this window rather than through requestUpdate(), which waits for the
  // platform's idle interval (5 ms on X11) before every frame.
  if (paintPending_) return;
  paintPending_ = true;
  QCoreApplication::postEvent(this, new QEvent(QEvent::UpdateRequest));
}

bool VtkWindow::event(QEvent* event) {
  if (event->type() == QEvent::UpdateRequest) {
    paintPending_ = false;
    paintNow();
    return true;
  }
  return QWindow::event(event);
}

void VtkWindow::exposeEvent(QExposeEvent*) {
  if (isExposed()) paintNow();
}

void VtkWindow::resizeEvent(QResizeEvent* event) {
  vtk_.resize(event->size().width(), event->size().height());
  if (isExposed()) schedulePaint();
}

void VtkWindow::paintNow() {
  if (!isExposed() || !begin()) return;
  vtk_.paint();  // VTK blits its frame into the window's back buffer, bound now
  context_->swapBuffers(this);
}

QImage VtkWindow::grabFramebuffer() {
  if (!begin()) return {};
  vtk_.paint();
  const double dpr = devicePixelRatio();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  QImage image(w, h, QImage::Format_RGBA8888);
  QOpenGLFunctions* gl = context_->functions();
  gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
  gl->glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.bits());
  // OpenGL's rows run bottom up; the frame drawn is not shown, the next paint draws it again.
  QImage frame = image.mirrored().convertToFormat(QImage::Format_RGB32);
  frame.setDevicePixelRatio(dpr);
  return frame;
}

}  // namespace trajex::gui
