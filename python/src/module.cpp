// The `trajex` Python module: the operations layer (trajex::ops) for Python and notebooks.
// Nothing here computes; it turns keyword arguments into ops requests, releases the GIL while
// an operation runs, and hands back NumPy arrays over trajex's own buffers and report dicts.

#include <pybind11/pybind11.h>

#include "errors.h"
#include "operations.h"
#include "take.h"
#include "trajex/core/version.h"

namespace py = pybind11;

PYBIND11_MODULE(trajex, m) {
  m.doc() =
      "trajex: motion-capture takes (BVH, CMU ASF/AMC) as NumPy arrays, and the operations of "
      "the trajex command line — filter, stretch, exaggerate, retarget, compose, segment, "
      "segment_eval — with its options as keyword arguments.";
  m.attr("__version__") = trajex::kVersion;
  trajex::python::addErrors(m);
  trajex::python::addTake(m);
  trajex::python::addOperations(m);
}
