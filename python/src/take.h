#pragma once

// trajex.Take: a loaded (or computed) take — skeleton, motion and where it came from — with its
// world joint positions computed once, on first use, and shared by every array positions()
// returns and by the operations run on it.

#include <pybind11/pybind11.h>

#include <optional>

#include "trajex/core/io/take.h"
#include "trajex/core/trajectories.h"

namespace trajex::python {

class Take {
 public:
  explicit Take(core::io::Take take) : take_(std::move(take)) {}
  // A computed take whose positions are known already (after IK).
  Take(core::io::Take take, core::Trajectories positions)
      : take_(std::move(take)), positions_(std::move(positions)) {}

  const core::io::Take& take() const { return take_; }
  // Forward kinematics on first use; called with the GIL held, so once.
  const core::Trajectories& positions();

 private:
  core::io::Take take_;
  std::optional<core::Trajectories> positions_;
};

// A new trajex.Take object.
pybind11::object newTake(core::io::Take take, std::optional<core::Trajectories> positions = {});

// Adds trajex.Take and trajex.load.
void addTake(pybind11::module_& module);

}  // namespace trajex::python
