#include "errors.h"

#include <cctype>

#include "json_to_python.h"
#include "trajex/core/error.h"

namespace py = pybind11;

namespace trajex::python {

std::string keywordOf(const std::string& where) {
  if (where.size() < 3 || where.compare(0, 2, "--") != 0 ||
      !std::islower(static_cast<unsigned char>(where[2])))
    return where;
  std::string out;
  std::size_t i = 2;
  for (; i < where.size() && where[i] != ' '; ++i) out += where[i] == '-' ? '_' : where[i];
  return out + where.substr(i);
}

void addErrors(py::module_& m) {
  // Kept for the life of the interpreter: the translator below raises it.
  static py::handle errorType = PyErr_NewExceptionWithDoc(
      "trajex.Error",
      "A file, option or value trajex cannot use (the CLI's exit code 2).\n\n"
      "str(e) is 'FILE:LINE: what was expected'. Attributes: file (the file, keyword argument or\n"
      "'file: /json/pointer' it names, or None), line (1-based, or None), message (what was\n"
      "expected, without the file and line).",
      PyExc_ValueError, nullptr);
  if (!errorType) throw py::error_already_set();
  m.add_object("Error", errorType);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::InputError& e) {
      // Options are named as this module's keyword arguments; the text is formatted as the
      // CLI formats it.
      const std::string where = keywordOf(e.file());
      const core::InputError named(where, e.line(), e.message());
      py::object error = py::reinterpret_borrow<py::object>(errorType)(text(named.what()));
      error.attr("file") = where.empty() ? py::object(py::none()) : text(where);
      error.attr("line") = e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none());
      error.attr("message") = text(e.message());
      PyErr_SetObject(errorType.ptr(), error.ptr());
    }
  });
}

}  // namespace trajex::python
