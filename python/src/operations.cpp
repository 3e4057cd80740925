#include "operations.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <tuple>

#include "arrays.h"
#include "json_to_python.h"
#include "keywords.h"
#include "take.h"
#include "trajex/core/error.h"
#include "trajex/ops/compose.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/filter.h"
#include "trajex/ops/fit.h"
#include "trajex/ops/load.h"
#include "trajex/ops/options.h"
#include "trajex/ops/report_json.h"
#include "trajex/ops/request_args.h"
#include "trajex/ops/retarget.h"
#include "trajex/ops/segment.h"
#include "trajex/ops/segment_benchmark.h"
#include "trajex/scene/scene.h"
#include "trajex/segmentation/segments_io.h"

namespace py = pybind11;
using Path = std::filesystem::path;

namespace trajex::python {

namespace {

// What the operations return. Arrays own the buffers the operation made (no copy) or view a
// Take's; reports are the dicts of the JSON the CLI's --report writes.
struct Filtered {
  py::object positions, response, boneLengths, boneChange, bones, report;
  int firstFrame = 0;
};
struct Stretched {
  py::object positions, report;
};
struct Exaggerated {
  py::object take, targets, report;
};
struct Retargeted {
  py::object take, report;
};
struct Character {
  py::object name, summary, take, source;
};
struct Scene {
  py::object characters, contacts, report;
};
struct Segmentation {
  py::object cuts, segments, cue, cueName, report;
  int frames = 0;
};

// A number the CLI would have refused as text ("nan", "inf"): options with NaN for "not given"
// must never take it from a value.
double given(std::optional<double> value, const std::string& option) {
  return value ? ops::finiteNumber(*value, option) : std::numeric_limits<double>::quiet_NaN();
}

std::string pathText(const std::optional<Path>& path) {
  return path ? path->string() : "";
}

const ops::FitArgs kFitDefaults;
const ops::FilterArgs kFilterDefaults;
const ops::ExaggerateArgs kExaggerateDefaults;
const ops::RetargetArgs kRetargetDefaults;
const ops::SegmentMethodArgs kSegmentDefaults;

// --- end points (stretch, exaggerate) ---

ops::FitArgs fitArgs(const py::object& target, const std::optional<Path>& targetsJson,
                     std::optional<double> stretch, const py::object& joints,
                     const py::object& frames, const py::object& sigmaRange,
                     const std::string& boundary, double extrapolation, const std::string& after,
                     const std::string& blend, const std::string& easeIn) {
  ops::FitArgs a;
  Targets t = targets(target, "target");
  a.targets = std::move(t.texts);
  a.targetPoints = std::move(t.points);
  a.targetsJson = pathText(targetsJson);
  a.factor = given(stretch, "--stretch");
  a.joints = listText(joints, "joints");
  a.frames = framesText(frames, "frames");
  a.sigmaRange = listText(sigmaRange, "sigma_range");
  a.boundary = boundary;
  a.extrapolation = extrapolation;
  a.after = after;
  a.blend = blend;
  a.easeIn = easeIn;
  return a;
}

auto fitKeywords() {
  return std::make_tuple(
      py::arg("target") = py::none(), py::arg("targets_json") = py::none(),
      py::arg("stretch") = py::none(), py::arg("joints") = py::none(),
      py::arg("frames") = py::none(), py::arg("sigma_range") = py::none(),
      py::arg("boundary") = kFitDefaults.boundary,
      py::arg("extrapolation") = kFitDefaults.extrapolation, py::arg("after") = kFitDefaults.after,
      py::arg("blend") = kFitDefaults.blend, py::arg("ease_in") = kFitDefaults.easeIn);
}

Stretched stretch(Take& take, const py::object& target, const std::optional<Path>& targetsJson,
                  std::optional<double> factor, const py::object& joints, const py::object& frames,
                  const py::object& sigmaRange, const std::string& boundary, double extrapolation,
                  const std::string& after, const std::string& blend, const std::string& easeIn) {
  const ops::FitArgs args = fitArgs(target, targetsJson, factor, joints, frames, sigmaRange,
                                    boundary, extrapolation, after, blend, easeIn);
  if (!args.given())
    throw core::InputError("stretch", 0, "give target=, targets_json= or stretch=K");
  const ops::FitRequest request = ops::fitRequest(args);
  const core::Trajectories& positions = take.positions();
  ops::FitResult r;
  {
    py::gil_scoped_release release;
    r = ops::fitEndPoints(take.take(), positions, request);
  }
  Stretched out;
  out.report = toPython(ops::stretchReport(r.report, take.take().motionPath));
  out.positions = ownTrajectories(std::move(r.positions));
  return out;
}

// --- whole-take filter ---

Filtered filter(Take& take, const std::string& mode, const std::string& sigma,
                std::optional<double> amount, const std::string& boundary, const py::object& frames,
                bool response, bool boneLengths) {
  ops::FilterArgs a;
  a.mode = mode;
  a.sigma = sigma;
  a.amount = given(amount, "--amount");
  a.boundary = boundary;
  ops::FilterRequest request = ops::filterRequest(a);
  const std::string range = framesText(frames, "frames");
  if (!range.empty()) request.range = ops::parseFrameRange(range, "--frames");
  request.response = response;
  request.boneLengths = boneLengths;
  const core::io::Take& k = take.take();
  const core::Trajectories& positions = take.positions();
  ops::FilterResult r;
  {
    py::gil_scoped_release release;
    r = ops::filter(k, positions, request);
  }
  Filtered out;
  out.firstFrame = r.firstFrame;
  out.report = toPython(ops::toJson(r.report));
  out.positions = ownTrajectories(std::move(r.filtered));
  out.response = r.response ? py::object(ownTrajectories(std::move(*r.response))) : py::none();
  out.boneLengths = out.boneChange = out.bones = py::none();
  if (r.bones) {
    py::list names;
    for (int j : r.bones->bones)
      names.append(text(k.skeleton.name(k.skeleton.parent(j)) + "-" + k.skeleton.name(j)));
    out.bones = names;
    out.boneLengths = ownMatrix(std::move(r.bones->length));
    out.boneChange = ownMatrix(std::move(r.bones->relative));
  }
  return out;
}

// --- exaggerate: a filter or end points, then IK ---

core::io::Take computedTake(const core::io::Take& source, core::Skeleton skeleton,
                            core::Motion motion) {
  core::io::Take t;
  t.skeleton = std::move(skeleton);
  t.motion = std::move(motion);
  t.format = core::io::Format::Bvh;
  t.motionPath = source.motionPath;  // its source, so messages and reports name it
  return t;
}

Exaggerated exaggerate(Take& take, const py::object& target, const std::optional<Path>& targetsJson,
                       std::optional<double> factor, const py::object& joints,
                       const py::object& frames, const py::object& sigmaRange,
                       const std::string& boundary, double extrapolation, const std::string& after,
                       const std::string& blend, const std::string& easeIn,
                       const std::optional<std::string>& mode, const std::string& sigma,
                       std::optional<double> amount, bool keepFeet, bool jointLimits, int threads) {
  ops::ExaggerateArgs a;
  a.fit = fitArgs(target, targetsJson, factor, joints, frames, sigmaRange, boundary, extrapolation,
                  after, blend, easeIn);
  a.filter.mode = mode.value_or("");
  a.filter.sigma = sigma;
  a.filter.amount = given(amount, "--amount");
  a.keepFeet = keepFeet;
  a.jointLimits = jointLimits;
  a.threads = threads;
  const ops::ExaggerateRequest request = ops::exaggerateRequest(a);
  const core::Trajectories& positions = take.positions();
  ops::ExaggerateResult r;
  {
    py::gil_scoped_release release;
    r = ops::exaggerate(take.take(), positions, request);
  }
  Exaggerated out;
  out.report = toPython(ops::toJson(r.report, r.skeleton));
  out.targets = ownTrajectories(std::move(r.targets));
  out.take = newTake(computedTake(take.take(), std::move(r.skeleton), std::move(r.motion)),
                     std::move(r.positions));
  return out;
}

// --- retarget ---

Retargeted retarget(Take& take, const std::string& to, std::optional<double> age,
                    std::optional<double> height, const std::string& method,
                    std::optional<double> velocityRatio, std::optional<double> sourceHeight,
                    const std::optional<Path>& map) {
  ops::RetargetArgs a;
  a.to = to;
  a.map = pathText(map);
  // 0 is the CLI's "not given"; a 0 given here is refused like any value out of range.
  if (age) a.age = *age == 0 ? std::numeric_limits<double>::quiet_NaN() : *age;
  if (height) a.height = *height == 0 ? std::numeric_limits<double>::quiet_NaN() : *height;
  a.method = method;
  if (velocityRatio)
    a.velocityRatio =
        ops::numberWithin(*velocityRatio, ops::kVelocityRatioBounds, "--velocity-ratio");
  if (sourceHeight)
    a.sourceHeight = ops::numberWithin(*sourceHeight, ops::kSourceHeightBounds, "--source-height");
  const ops::RetargetRequest request = ops::retargetRequest(a);
  ops::RetargetResult r;
  {
    py::gil_scoped_release release;
    r = ops::retarget(take.take(), request);
  }
  Retargeted out;
  out.report = toPython(ops::toJson(r.report));
  out.take = newTake(computedTake(take.take(), std::move(r.skeleton), std::move(r.motion)));
  return out;
}

// --- compose ---

Scene compose(const Path& scenePath) {
  const std::string path = scenePath.string();
  ops::ComposeResult r;
  {
    py::gil_scoped_release release;
    r = ops::compose(scene::readScene(path));
  }
  Scene out;
  out.report = toPython(ops::composeReport(r, path));
  py::list characters, contacts;
  for (ops::ComposedCharacter& c : r.characters) {
    Character character;
    character.name = text(c.name);
    character.summary = text(c.summary);
    character.take = newTake(std::move(c.take));
    character.source = newTake(std::move(c.source), std::move(c.sourcePositions));
    characters.append(py::cast(std::move(character)));
  }
  for (const ops::ContactReport& c : r.contacts) contacts.append(toPython(ops::toJson(c)));
  out.characters = characters;
  out.contacts = contacts;
  return out;
}

// --- segment ---

ops::SegmentMethodArgs segmentArgs(const std::string& method, const py::object& sigma,
                                   const py::object& window, double spreadFloor, double poseFloor,
                                   const std::string& minLength, double threshold,
                                   double prominence, bool keepTransitions, bool vote, int votes,
                                   double pcaKSigma, double ppcaRise) {
  ops::SegmentMethodArgs a;
  a.method = method;
  a.sigmas = stringList(sigma, "sigma");
  a.windows = numberList(window, "window");
  a.spreadFloor = spreadFloor;
  a.poseFloor = poseFloor;
  a.minLength = minLength;
  a.threshold = threshold;
  a.prominence = prominence;
  a.keepTransitions = keepTransitions;
  a.vote = vote;
  a.votes = votes;
  a.pca.kSigma = pcaKSigma;
  a.ppca.peakRise = ppcaRise;
  return a;
}

auto segmentKeywords() {
  const ops::SegmentMethodArgs& d = kSegmentDefaults;
  py::list sigmas, windows;
  for (const std::string& s : d.sigmas) sigmas.append(s);
  for (double w : d.windows) windows.append(w);
  return std::make_tuple(py::arg("method") = d.method, py::arg("sigma") = sigmas,
                         py::arg("window") = windows, py::arg("spread_floor") = d.spreadFloor,
                         py::arg("pose_floor") = d.poseFloor, py::arg("min_length") = d.minLength,
                         py::arg("threshold") = d.threshold, py::arg("prominence") = d.prominence,
                         py::arg("keep_transitions") = d.keepTransitions, py::arg("vote") = d.vote,
                         py::arg("votes") = d.votes, py::arg("pca_ksigma") = d.pca.kSigma,
                         py::arg("ppca_rise") = d.ppca.peakRise);
}

Segmentation segment(Take& take, const std::string& method, const py::object& sigma,
                     const py::object& window, double spreadFloor, double poseFloor,
                     const std::string& minLength, double threshold, double prominence,
                     bool keepTransitions, bool vote, int votes, double pcaKSigma,
                     double ppcaRise) {
  const segmentation::SegmentRequest request = ops::segmentRequest(
      segmentArgs(method, sigma, window, spreadFloor, poseFloor, minLength, threshold, prominence,
                  keepTransitions, vote, votes, pcaKSigma, ppcaRise));
  const core::io::Take& k = take.take();
  const core::Trajectories& positions = take.positions();
  ops::SegmentResult r;
  {
    py::gil_scoped_release release;
    r = ops::segment(k, positions, request);
  }
  Segmentation out;
  out.frames = k.motion.frameCount();
  // The --json file's own text, read back: the dict is that file, by construction.
  const nlohmann::json json = nlohmann::json::parse(segmentation::formatSegmentsJson(
      r.segments, k.motion.frameTime(), k.motionPath,
      {{"metres_per_unit", k.skeleton.lengthUnit().metresPerUnit}}));
  out.report = toPython(json);
  out.segments = out.report["segments"];
  out.cuts = py::cast(r.cuts);
  out.cueName = text(r.cue.name);
  out.cue = ownVector(std::move(r.cue.values));
  return out;
}

// --- segment-eval ---

py::object segmentEval(const py::object& pred, const Path& truth, const std::string& trial,
                       const std::string& tolerance, double fps) {
  ops::EvaluateRequest request;
  request.labels = truth.string();
  request.trial = trial;
  request.toleranceS = ops::parseSeconds(tolerance, "--tolerance");
  request.fps = ops::numberWithin(fps, ops::kFrameRateBounds, "--fps");
  if (py::isinstance<Segmentation>(pred)) {
    const Segmentation& s = pred.cast<const Segmentation&>();
    return toPython(
        ops::toJson(ops::evaluate(request, s.cuts.cast<std::vector<int>>(), s.frames, "pred")));
  }
  const std::string csv = pred.cast<Path>().string();
  ops::EvaluateReport r;
  {
    py::gil_scoped_release release;
    r = ops::evaluateFile(request, csv);
  }
  return toPython(ops::toJson(r));
}

py::object segmentEvalBenchmark(const Path& benchmark, const std::string& half,
                                const std::string& method, const py::object& sigma,
                                const py::object& window, double spreadFloor, double poseFloor,
                                const std::string& minLength, double threshold, double prominence,
                                bool keepTransitions, bool vote, int votes, double pcaKSigma,
                                double ppcaRise) {
  const segmentation::SegmentRequest request = ops::segmentRequest(
      segmentArgs(method, sigma, window, spreadFloor, poseFloor, minLength, threshold, prominence,
                  keepTransitions, vote, votes, pcaKSigma, ppcaRise));
  const std::string folder = benchmark.string();
  ops::BenchmarkReport r;
  {
    py::gil_scoped_release release;
    r = ops::evaluateBenchmark(folder, half, request);
  }
  return toPython(ops::toJson(r));
}

// m.def(name, f, leading..., the tuples' keywords..., doc).
template <class F, class... Leading, class... Keywords>
void define(py::module_& m, const char* name, F f, const char* doc, std::tuple<Leading...> leading,
            Keywords... keywords) {
  std::apply(
      [&](auto&&... lead) {
        std::apply([&](auto&&... kw) { m.def(name, f, lead..., kw..., doc); },
                   std::tuple_cat(keywords...));
      },
      leading);
}

}  // namespace

void addOperations(py::module_& m) {
  py::class_<Filtered>(m, "Filtered", "What trajex.filter returns.")
      .def_readonly("positions", &Filtered::positions,
                    "Filtered trajectories: frames × joints × 3 (rows from first_frame).")
      .def_readonly("first_frame", &Filtered::firstFrame,
                    "The take's frame of row 0 (the start of frames=, else 0).")
      .def_readonly("response", &Filtered::response,
                    "The LoG response j ⊗ G''σ (with response=True), like positions; else None.")
      .def_readonly("bone_lengths", &Filtered::boneLengths,
                    "Filtered bones' lengths, frames × bones (with bone_lengths=True); else None.")
      .def_readonly("bone_change", &Filtered::boneChange,
                    "(filtered − original) / original per bone, frames × bones; else None.")
      .def_readonly("bones", &Filtered::bones, "'parent-child' name of every bone column.")
      .def_readonly("report", &Filtered::report, "mode, sigma, sigma_frames, boundary, ….");
  py::class_<Stretched>(m, "Stretched", "What trajex.stretch returns.")
      .def_readonly("positions", &Stretched::positions, "Trajectories: frames × joints × 3.")
      .def_readonly("report", &Stretched::report, "The JSON of `trajex stretch --report`.");
  py::class_<Exaggerated>(m, "Exaggerated", "What trajex.exaggerate returns.")
      .def_readonly("take", &Exaggerated::take,
                    "The result after IK (BVH layout; take.positions() is the result's).")
      .def_readonly("targets", &Exaggerated::targets,
                    "What the IK followed (the filtered or fitted trajectories).")
      .def_readonly("report", &Exaggerated::report, "The JSON of `trajex exaggerate --report`.");
  py::class_<Retargeted>(m, "Retargeted", "What trajex.retarget returns.")
      .def_readonly("take", &Retargeted::take, "The retargeted take.")
      .def_readonly("report", &Retargeted::report, "The JSON of `trajex retarget --report`.");
  py::class_<Character>(m, "Character", "One character of a composed scene.")
      .def_readonly("name", &Character::name)
      .def_readonly("summary", &Character::summary, "What was done to it, one line.")
      .def_readonly("take", &Character::take, "Placed in the scene, as compose writes its BVH.")
      .def_readonly("source", &Character::source,
                    "Before the exaggeration (after any retargeting), not placed.");
  py::class_<Scene>(m, "Scene", "What trajex.compose returns.")
      .def_readonly("characters", &Scene::characters, "A trajex.Character per character.")
      .def_readonly("contacts", &Scene::contacts, "Every contact's report.")
      .def_readonly("report", &Scene::report,
                    "The JSON of `trajex compose --report` (without the BVH files it writes).");
  py::class_<Segmentation>(m, "Segmentation", "What trajex.segment returns.")
      .def_readonly("cuts", &Segmentation::cuts, "Cut frames (0-based, the last of a segment).")
      .def_readonly("segments", &Segmentation::segments,
                    "segment, start_frame, end_frame, start_s, end_s, score of each.")
      .def_readonly("cue", &Segmentation::cue, "The cue the cuts were read from, per frame.")
      .def_readonly("cue_name", &Segmentation::cueName)
      .def_readonly("frames", &Segmentation::frames, "Frames of the take.")
      .def_readonly("report", &Segmentation::report, "The JSON of `trajex segment --json`.");

  define(m, "filter", &filter,
         R"(Filters every joint trajectory, as `trajex filter`: no IK.

mode: 'seed' (the exaggeration paper's inverted LoG) or 'cartoon' (Wang et al. 2006).
sigma: the width with its unit, '0.1s' or '6f'. amount: the cartoon amplitude A in s².
frames: 'a:b' or (a, b): only those frames, filtered as a clip of their own.)",
         std::make_tuple(py::arg("take"), py::kw_only(), py::arg("mode"), py::arg("sigma")),
         std::make_tuple(py::arg("amount") = py::none(),
                         py::arg("boundary") = kFilterDefaults.boundary,
                         py::arg("frames") = py::none(), py::arg("response") = false,
                         py::arg("bone_lengths") = false));
  define(m, "stretch", &stretch,
         R"(Moves chosen joints' end points, as `trajex stretch` (σ interpolation + rigid rotation).

target: {'JOINT': (x, y, z)} or 'JOINT=x,y,z' (file units); targets_json: a file;
stretch: K × the chord, for joints= (default all) over frames= ('a:b,c:d' or [(a, b), ...]).)",
         std::make_tuple(py::arg("take"), py::kw_only()), fitKeywords());
  const ops::ExaggerateArgs& e = kExaggerateDefaults;
  define(m, "exaggerate", &exaggerate,
         R"(Exaggerates a take and keeps it rigid with IK, as `trajex exaggerate`.

Either end points (target=, targets_json= or stretch=K with joints= and frames=, as
trajex.stretch) or a whole-take filter (amount=A [mode='cartoon'], or mode='seed' with sigma=).)",
         std::make_tuple(py::arg("take"), py::kw_only()), fitKeywords(),
         std::make_tuple(py::arg("mode") = py::none(), py::arg("sigma") = e.filter.sigma,
                         py::arg("amount") = py::none(), py::arg("keep_feet") = e.keepFeet,
                         py::arg("joint_limits") = e.jointLimits, py::arg("threads") = e.threads));
  const ops::RetargetArgs& t = kRetargetDefaults;
  define(m, "retarget", &retarget,
         R"(Retargets a take, as `trajex retarget`.

to='child' with age= (2–99) or height= (metres), method 'naive', 'velocity' or 'sync';
or to= a .bvh/.asf skeleton file with an optional joint map=.)",
         std::make_tuple(py::arg("take"), py::kw_only(), py::arg("to")),
         std::make_tuple(py::arg("age") = py::none(), py::arg("height") = py::none(),
                         py::arg("method") = t.method, py::arg("velocity_ratio") = py::none(),
                         py::arg("source_height") = py::none(), py::arg("map") = py::none()));
  m.def("compose", &compose, py::arg("scene"),
        "Builds a scene of several characters from a scene file, as `trajex compose`.");
  define(m, "segment", &segment,
         "Cuts a take into clips where the way the body moves changes, as `trajex segment`.",
         std::make_tuple(py::arg("take"), py::kw_only()), segmentKeywords());
  m.def("segment_eval", &segmentEval, py::arg("pred"), py::kw_only(), py::arg("truth"),
        py::arg("trial"), py::arg("tolerance") = "1s", py::arg("fps") = ops::EvaluateRequest{}.fps,
        R"(Scores cuts against labels, as `trajex segment-eval --truth --trial --pred`.

pred: a trajex.Segmentation or a segments CSV written by `trajex segment`; truth: a label CSV
such as cmu86_segments.csv; returns the --json dict (precision, recall, f1, matched, ...).)");
  define(m, "segment_eval_benchmark", &segmentEvalBenchmark,
         R"(Segments every take of a benchmark folder and scores it, as
`trajex segment-eval --benchmark FOLDER`; returns the --json dict.)",
         std::make_tuple(py::arg("benchmark"), py::kw_only(), py::arg("half") = "all"),
         segmentKeywords());
}

}  // namespace trajex::python
