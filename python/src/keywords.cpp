#include "keywords.h"

#include "trajex/core/error.h"

namespace py = pybind11;

namespace trajex::python {

namespace {

[[noreturn]] void wrongType(const char* keyword, const std::string& expected, py::handle value) {
  throw py::type_error(std::string(keyword) + ": expected " + expected + ", got " +
                       py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
}

bool isText(py::handle value) {
  return py::isinstance<py::str>(value);
}

}  // namespace

std::vector<std::string> stringList(py::handle value, const char* keyword) {
  if (isText(value)) return {value.cast<std::string>()};
  if (!py::isinstance<py::iterable>(value)) wrongType(keyword, "a str or a list of str", value);
  std::vector<std::string> out;
  for (py::handle item : value) {
    if (!isText(item)) wrongType(keyword, "a str or a list of str", item);
    out.push_back(item.cast<std::string>());
  }
  return out;
}

std::string listText(py::handle value, const char* keyword) {
  if (value.is_none()) return "";
  std::string out;
  for (const std::string& item : stringList(value, keyword)) out += (out.empty() ? "" : ",") + item;
  return out;
}

std::vector<double> numberList(py::handle value, const char* keyword) {
  const auto number = [&](py::handle item) {
    if (!py::isinstance<py::float_>(item) && !py::isinstance<py::int_>(item))
      wrongType(keyword, "a number or a list of numbers", item);
    return item.cast<double>();
  };
  if (!py::isinstance<py::iterable>(value)) return {number(value)};
  std::vector<double> out;
  for (py::handle item : value) out.push_back(number(item));
  return out;
}

std::string framesText(py::handle value, const char* keyword) {
  if (value.is_none()) return "";
  if (isText(value)) return value.cast<std::string>();
  const std::string expected = "'a:b', a pair (a, b) of frames or a list of pairs";
  const auto isPair = [](py::handle v) {
    if (!py::isinstance<py::sequence>(v) || isText(v) || py::len(v) != 2) return false;
    const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
    return py::isinstance<py::int_>(s[0]) && py::isinstance<py::int_>(s[1]);
  };
  const auto pairText = [](py::handle v) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
    return std::to_string(s[0].cast<long long>()) + ":" + std::to_string(s[1].cast<long long>());
  };
  if (isPair(value)) return pairText(value);
  if (!py::isinstance<py::iterable>(value)) wrongType(keyword, expected, value);
  std::string out;
  for (py::handle item : value) {
    if (!isPair(item)) wrongType(keyword, expected, item);
    out += (out.empty() ? "" : ",") + pairText(item);
  }
  return out;
}

Targets targets(py::handle value, const char* keyword) {
  Targets out;
  if (value.is_none()) return out;
  if (py::isinstance<py::dict>(value)) {
    for (const auto& [joint, point] : py::reinterpret_borrow<py::dict>(value)) {
      if (!isText(joint)) wrongType(keyword, "joint names as keys", joint);
      const std::vector<double> xyz = numberList(point, keyword);
      ops::NamedTarget t;
      t.joint = joint.cast<std::string>();
      t.where = std::string("--") + keyword;
      if (xyz.size() != 3)
        throw core::InputError(t.where, 0, "expected three coordinates for '" + t.joint + "'");
      t.point = {xyz[0], xyz[1], xyz[2]};
      out.points.push_back(t);
    }
    return out;
  }
  out.texts = stringList(value, keyword);
  return out;
}

}  // namespace trajex::python
