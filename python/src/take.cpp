#include "take.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>

#include "arrays.h"
#include "json_to_python.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/ops/load.h"
#include "trajex/ops/request_args.h"

namespace py = pybind11;

namespace trajex::python {

const core::Trajectories& Take::positions() {
  if (!positions_) positions_ = ops::positions(take_);
  return *positions_;
}

py::object newTake(core::io::Take take, std::optional<core::Trajectories> positions) {
  auto held = positions ? std::make_shared<Take>(std::move(take), std::move(*positions))
                        : std::make_shared<Take>(std::move(take));
  return py::cast(std::move(held));
}

namespace {

py::object pathOrNone(const std::string& path) {
  return path.empty() ? py::object(py::none()) : py::object(text(path));
}

py::object load(const std::filesystem::path& path,
                const std::optional<std::filesystem::path>& skeleton, std::optional<double> fps) {
  ops::LoadRequest request;
  request.file = path.string();
  if (skeleton) request.skeleton = skeleton->string();
  if (fps) request.fps = ops::numberWithin(*fps, ops::kFrameRateBounds, "--fps");
  core::io::Take take;
  {
    py::gil_scoped_release release;
    take = ops::load(request);
  }
  return newTake(std::move(take));
}

py::array positions(py::object self, const std::string& units) {
  Take& t = self.cast<Take&>();
  if (units != "file" && units != "m")
    throw core::InputError("units", 0, "expected file or m, found '" + units + "'");
  py::array view = viewTrajectories(t.positions(), self);
  if (units == "file") return view;
  const core::LengthUnit& unit = t.take().skeleton.lengthUnit();
  if (!unit.known)
    PyErr_WarnEx(PyExc_UserWarning,
                 ("the file does not state its length unit; using " + unit.description).c_str(), 1);
  // A new array: the scaled values are not stored anywhere.
  return py::reinterpret_steal<py::array>(
      PyNumber_Multiply(view.ptr(), py::float_(unit.metresPerUnit).ptr()));
}

void save(const Take& t, const std::filesystem::path& path) {
  const std::string out = path.string();
  ops::checkOutputs({{out, core::io::OutputKind::Take, "path"}}, ops::inputsOf(t.take()));
  py::gil_scoped_release release;
  core::io::writeTake(out, t.take().skeleton, t.take().motion);
}

}  // namespace

void addTake(py::module_& m) {
  py::class_<Take, std::shared_ptr<Take>>(m, "Take",
                                          R"(A take: skeleton, motion and where they came from.

Read one with trajex.load(); exaggerate(), retarget() and compose() return new ones.
Lengths are in the file's own unit (metres_per_unit converts them), frames are 0-based.)")
      .def_property_readonly(
          "joint_names",
          [](const Take& t) {
            py::list names;
            for (const core::Joint& j : t.take().skeleton.joints()) names.append(text(j.name));
            return names;
          },
          "Joint names in depth-first order (a parent before its children).")
      .def_property_readonly(
          "parents",
          [](const Take& t) {
            const auto parents = t.take().skeleton.parents();
            return std::vector<int>(parents.begin(), parents.end());
          },
          "Parent index of every joint, -1 for a root.")
      .def_property_readonly(
          "fps", [](const Take& t) { return t.take().motion.fps(); }, "Frames per second.")
      .def_property_readonly(
          "frame_time", [](const Take& t) { return t.take().motion.frameTime(); },
          "Seconds per frame.")
      .def_property_readonly("frame_count",
                             [](const Take& t) { return t.take().motion.frameCount(); })
      .def_property_readonly("joint_count",
                             [](const Take& t) { return t.take().skeleton.jointCount(); })
      .def_property_readonly(
          "duration", [](const Take& t) { return t.take().motion.duration(); },
          "frame_count × frame_time, seconds.")
      .def_property_readonly(
          "metres_per_unit",
          [](const Take& t) { return t.take().skeleton.lengthUnit().metresPerUnit; },
          "Metres per length unit of the file (guessed from the stature when unit_known is "
          "False).")
      .def_property_readonly("unit_known",
                             [](const Take& t) { return t.take().skeleton.lengthUnit().known; })
      .def_property_readonly(
          "unit", [](const Take& t) { return text(t.take().skeleton.lengthUnit().description); },
          "How the length unit is known, e.g. 'inches x 0.45 (ASF :units length 0.45)'.")
      .def_property_readonly(
          "file", [](const Take& t) { return pathOrNone(t.take().motionPath); },
          "The BVH or AMC file the take was read from (for a computed take, its source's).")
      .def_property_readonly(
          "skeleton_file", [](const Take& t) { return pathOrNone(t.take().skeletonPath); },
          "The ASF of an AMC take, the BVH file itself for BVH.")
      .def_property_readonly(
          "format", [](const Take& t) { return std::string(core::choiceName(t.take().format)); },
          "'bvh' or 'asf/amc'.")
      .def("positions", &positions, py::kw_only(), py::arg("units") = "file",
           R"(World position of every joint on every frame: frames × joints × 3 float64.

units="file" (the default) returns a read-only view of the take's own buffer, no copy: every
call shares it (computed once, on the first call), and the array keeps the take alive (its base).
It is not in C order: strides (8, 24·frames, 8·frames) bytes, trajex's joint-major layout, in
which each joint's x, y and z over time are contiguous; numpy.ascontiguousarray(p) makes a C copy.
units="m" returns a new array scaled by metres_per_unit (a UserWarning when the unit is guessed).)")
      .def(
          "channels",
          [](py::object self) {
            const core::ChannelMatrix& c = self.cast<Take&>().take().motion.channels();
            return viewRowMajor(c.data(), c.rows(), c.cols(), self);
          },
          R"(The raw channel values as read: frames × channels float64, a read-only C-order view
of the take's buffer (no copy). Angles in the file's unit; see channel_names.)")
      .def_property_readonly(
          "channel_names",
          [](const Take& t) {
            py::list names;
            for (const core::Joint& j : t.take().skeleton.joints())
              for (core::Channel c : j.channels)
                names.append(text(j.name + "." + std::string(core::channelName(c))));
            return names;
          },
          "'JOINT.Xrotation' for every column of channels().")
      .def("save", &save, py::arg("path"),
           "Writes the take as `trajex convert -o PATH` does, in the format the extension names: "
           ".bvh, or .glb/.gltf (glTF 2.0, in metres); atomically, never over the take's own "
           "files.")
      .def("__repr__", [](const Take& t) {
        const core::io::Take& k = t.take();
        return "<trajex.Take " + (k.motionPath.empty() ? std::string("(computed)") : k.motionPath) +
               ": " + std::to_string(k.skeleton.jointCount()) + " joints, " +
               std::to_string(k.motion.frameCount()) + " frames at " +
               std::to_string(k.motion.fps()) + " fps>";
      });

  m.def("load", &load, py::arg("path"), py::arg("skeleton") = py::none(),
        py::arg("fps") = py::none(),
        R"(Reads a take (BVH, or an AMC with its ASF skeleton) as `trajex info FILE` does.

skeleton: the ASF of an AMC take (default: the one .asf beside it).
fps: the frame rate of an AMC take, which stores none (default 120, CMU's).
Raises trajex.Error naming the file and line of anything it cannot read.)");
}

}  // namespace trajex::python
