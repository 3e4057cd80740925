#pragma once

// trajex.Error: what the operations refuse (core::InputError) as a Python exception, a subclass
// of ValueError carrying the file (or option, or JSON field), the line and the message.

#include <pybind11/pybind11.h>

namespace trajex::python {

// Creates trajex.Error in `module` and translates core::InputError into it from then on.
void addErrors(pybind11::module_& module);

// The keyword argument a command-line option is in this module: "--sigma-range" →
// "sigma_range"; "--to child" → "to child". Anything else is returned as it is.
std::string keywordOf(const std::string& where);

}  // namespace trajex::python
