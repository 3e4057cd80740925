#pragma once

// Reports as Python objects: the JSON the CLI's --report writes (ops/report_json.h), turned into
// dicts, lists, str, int, float, bool and None.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>

namespace trajex::python {

// Text from a file (joint names, paths) as str; bytes that are not UTF-8 (names from other
// systems) are replaced, as ops::dump replaces them, rather than raising.
pybind11::str text(const std::string& bytes);

// A number that is not finite becomes None, as ops::dump writes it as null.
pybind11::object toPython(const nlohmann::json& json);

}  // namespace trajex::python
