#pragma once

// The operations as module functions — filter, stretch (fit end points), exaggerate, retarget,
// compose, segment, segment_eval — taking the CLI's options as keyword arguments (underscored:
// keep_feet=) read by the same functions the CLI reads them with (ops/request_args.h), and
// returning arrays and the report dicts the CLI's --report files hold.

#include <pybind11/pybind11.h>

namespace trajex::python {

void addOperations(pybind11::module_& module);

}  // namespace trajex::python
