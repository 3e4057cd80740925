#pragma once

// Keyword arguments as the text the command line would have read: the operations' option
// structs (trajex/ops/request_args.h) hold what users type, so a Python value that is not a
// string (a list of joints, a frame range as a tuple) is written as that text and read by the
// same parser, with the same errors.

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "trajex/ops/options.h"

namespace trajex::python {

// None → "", "a,b" as it is, or an iterable of str joined with ','.
std::string listText(pybind11::handle value, const char* keyword);
// None → "", "a:b[,c:d]" as it is, a pair (a, b) of ints, or an iterable of pairs.
std::string framesText(pybind11::handle value, const char* keyword);
// A str, or an iterable of str.
std::vector<std::string> stringList(pybind11::handle value, const char* keyword);
// A number, or an iterable of numbers.
std::vector<double> numberList(pybind11::handle value, const char* keyword);

// End points: None; {"JOINT": (x, y, z), ...}; "JOINT=x,y,z"; or an iterable of such strings.
struct Targets {
  std::vector<std::string> texts;        // parsed by ops (parseTarget)
  std::vector<ops::NamedTarget> points;  // given as numbers
};
Targets targets(pybind11::handle value, const char* keyword);

}  // namespace trajex::python
