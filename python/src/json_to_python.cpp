#include "json_to_python.h"

#include <cmath>

namespace py = pybind11;

namespace trajex::python {

py::str text(const std::string& bytes) {
  return py::reinterpret_steal<py::str>(
      PyUnicode_DecodeUTF8(bytes.data(), static_cast<Py_ssize_t>(bytes.size()), "replace"));
}

py::object toPython(const nlohmann::json& j) {
  using Type = nlohmann::json::value_t;
  switch (j.type()) {
    case Type::null:
    case Type::discarded:
      return py::none();
    case Type::boolean:
      return py::bool_(j.get<bool>());
    case Type::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Type::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Type::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case Type::string:
      return text(j.get_ref<const std::string&>());
    case Type::array: {
      py::list list;
      for (const nlohmann::json& item : j) list.append(toPython(item));
      return list;
    }
    case Type::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[text(key)] = toPython(value);
      return dict;
    }
    case Type::binary:
      break;
  }
  throw std::logic_error("a report holds binary JSON");
}

}  // namespace trajex::python
