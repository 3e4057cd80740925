#include "vtk_view.h"

namespace trajex::gui {

VtkView::VtkView(bool interactive, QWidget* parent)
    : QOpenGLWidget(parent), vtk_(*this, interactive) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
}

VtkView::~VtkView() {
  makeCurrent();
  vtk_.release();  // while the context still exists
  doneCurrent();
}

void VtkView::initializeGL() {
  vtk_.initialize(width(), height());
}

void VtkView::resizeGL(int w, int h) {
  vtk_.resize(w, h);
}

void VtkView::paintGL() {
  vtk_.paint();  // into the widget's framebuffer, which Qt has bound
}

}  // namespace trajex::gui
