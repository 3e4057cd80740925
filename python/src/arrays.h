#pragma once

// NumPy arrays over trajex's own buffers, without copying: a view of storage that an owner
// object keeps alive (the array's base), or an array that takes a buffer over (its base is a
// capsule that frees it). Every array is read-only: views share the take's cached positions
// with later operations and with each other, so a write through one would change them all
// (copy with numpy.array(a) to edit).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <vector>

#include "trajex/core/trajectories.h"

namespace trajex::python {

// frames × joints × 3 float64 over Trajectories' column-major frames × (3 · joints) storage:
// strides (8, 24 · frames, 8 · frames) bytes, so each joint's x, y and z channels stay
// contiguous as trajex stores them (not C order; numpy.ascontiguousarray makes a C copy).
pybind11::array viewTrajectories(const core::Trajectories& trajectories, pybind11::handle owner);
pybind11::array ownTrajectories(core::Trajectories&& trajectories);

// rows × columns float64 over a column-major Eigen matrix (Fortran order).
pybind11::array ownMatrix(Eigen::MatrixXd&& matrix);
// rows × columns float64 over a row-major Eigen matrix (C order).
pybind11::array viewRowMajor(const double* data, Eigen::Index rows, Eigen::Index columns,
                             pybind11::handle owner);

pybind11::array ownVector(std::vector<double>&& values);

}  // namespace trajex::python
