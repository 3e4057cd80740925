#include "arrays.h"

#include <memory>
#include <utility>

namespace py = pybind11;

namespace trajex::python {

namespace {

constexpr py::ssize_t kDouble = sizeof(double);

py::array readOnly(py::array array) {
  array.attr("flags").attr("writeable") = false;
  return array;
}

// A capsule that owns `value` (moved to the heap) and frees it with the last array over it.
template <class T>
std::pair<T*, py::capsule> owned(T&& value) {
  auto held = std::make_unique<T>(std::move(value));
  T* raw = held.get();
  py::capsule capsule(raw, [](void* p) { delete static_cast<T*>(p); });
  held.release();  // the capsule owns it now
  return {raw, std::move(capsule)};
}

}  // namespace

py::array viewTrajectories(const core::Trajectories& t, py::handle owner) {
  const py::ssize_t frames = t.frameCount();
  return readOnly(
      py::array(py::dtype::of<double>(), {frames, py::ssize_t(t.jointCount()), py::ssize_t(3)},
                {kDouble, 3 * frames * kDouble, frames * kDouble}, t.data().data(), owner));
}

py::array ownTrajectories(core::Trajectories&& t) {
  auto [held, capsule] = owned(std::move(t));
  return viewTrajectories(*held, capsule);
}

py::array ownMatrix(Eigen::MatrixXd&& m) {
  auto [held, capsule] = owned(std::move(m));
  const py::ssize_t rows = held->rows();
  return readOnly(py::array(py::dtype::of<double>(), {rows, py::ssize_t(held->cols())},
                            {kDouble, rows * kDouble}, held->data(), capsule));
}

py::array viewRowMajor(const double* data, Eigen::Index rows, Eigen::Index columns,
                       py::handle owner) {
  return readOnly(py::array(py::dtype::of<double>(), {py::ssize_t(rows), py::ssize_t(columns)},
                            {py::ssize_t(columns) * kDouble, kDouble}, data, owner));
}

py::array ownVector(std::vector<double>&& values) {
  auto [held, capsule] = owned(std::move(values));
  return readOnly(py::array(py::dtype::of<double>(), {py::ssize_t(held->size())}, {kDouble},
                            held->data(), capsule));
}

}  // namespace trajex::python
