#include "vtk_view_widget.h"

#include <QVBoxLayout>

#include "vtk_view.h"
#include "vtk_window.h"

namespace trajex::gui {

VtkViewWidget::VtkViewWidget(bool interactive, VtkSurface surface, QWidget* parent)
    : QWidget(parent) {
  QWidget* content = nullptr;
  if (surface == VtkSurface::NativeWindow) {
    window_ = new VtkWindow(interactive);
    content = QWidget::createWindowContainer(window_, this);
    content->setFocusPolicy(Qt::StrongFocus);
  } else {
    view_ = new VtkView(interactive, this);
    content = view_;
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(content);
  setMinimumSize(160, 120);
}

VtkBridge& VtkViewWidget::vtk() {
  return window_ ? window_->vtk() : view_->vtk();
}

void VtkViewWidget::requestPaint() {
  vtk().requestRender();
}

QImage VtkViewWidget::grabFramebuffer() {
  return window_ ? window_->grabFramebuffer() : view_->grabFramebuffer();
}

QWindow* VtkViewWidget::nativeWindow() const {
  return window_;
}

QWidget* VtkViewWidget::glWidget() const {
  return view_;
}

}  // namespace trajex::gui
