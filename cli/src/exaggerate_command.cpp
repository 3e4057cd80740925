#include <fmt/core.h>

#include "bodies.h"
#include "commands.h"
#include "common.h"
#include "fit_options.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/surface_files.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/report_json.h"

namespace trajex::cli {

namespace {
struct ExaggerateCommandArgs {
  ops::LoadRequest take;
  ops::ExaggerateArgs exaggerate;
  std::string units = "file";
  std::string output;
  std::string report;
};
// --surface: the body's surface filtered over the take (or --frames), written as vertex animation.
int exaggerateSurface(const ExaggerateCommandArgs& a) {
  const ops::SurfaceRequest request = ops::surfaceRequest(a.exaggerate);
  const ops::SurfaceArgs& s = a.exaggerate.surface;
  const core::io::Take take = ops::load(a.take);
  ops::checkOutputs({output(a.output, core::io::OutputKind::Surface, "--output"),
                     output(s.mesh, core::io::OutputKind::Mesh, "--mesh"),
                     output(a.report, core::io::OutputKind::Report, "--report")},
                    ops::inputsOf(take));
  const core::BodyMesh body = buildBody(take.skeleton, take.motion, s.age, "--surface");
  const ops::SurfaceResult r = ops::exaggerateSurface(take, ops::positions(take), body, request);
  const double metres = r.report.metresPerUnit;
  core::io::writeSurface(a.output, r.surface, metres, r.report.firstFrame);
  if (!s.mesh.empty()) core::io::writeSurfaceMesh(s.mesh, body.triangles, r.surface, 0, metres);
  if (!a.report.empty()) {
    nlohmann::json report = ops::toJson(r.report);
    report["output"] = a.output;
    if (!s.mesh.empty()) report["mesh"] = s.mesh;
    core::io::writeFileAtomically(a.report, ops::dump(report));
  }
  const core::SurfaceFilterReport& f = r.report.perFrame;
  fmt::print("wrote {} ({} frames of {} vertices); volume change {:.2f} % (largest, filtered){}\n",
             a.output, r.surface.frameCount, r.surface.vertexCount,
             100 * f.maxFilteredVolumeChange(),
             request.keepVolume ? fmt::format(", {:.1e} % kept", 100 * f.maxVolumeChange())
                                : std::string());
  fmt::print("flipped triangles: {} over {} frames\n", f.flippedTriangleFrames(),
             f.framesWithFlips());
  return 0;
}

}  // namespace

Action addExaggerateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("exaggerate",
                                 "Exaggerate a take (end-point targets, stretch or cartoon filter) "
                                 "and keep it rigid with IK; writes BVH or glTF");
  auto a = std::make_shared<ExaggerateCommandArgs>();
  addTakeOptions(*cmd, a->take);
  addFitOptions(*cmd, a->exaggerate.fit);
  addFilterOptions(*cmd, a->exaggerate.filter, "Filter the whole take instead:", false);
  cmd->add_flag("--keep-feet", a->exaggerate.keepFeet,
                "Hold planted feet where they land (less foot sliding)");
  cmd->add_flag("--joint-limits", a->exaggerate.jointLimits,
                "Keep joints within the skeleton's dofs and limits (ASF)");
  cmd->add_option("--threads", a->exaggerate.threads, "Threads for IK (default: all cores)")
      ->check(numberFrom(ops::kThreadsBounds));
  ops::SurfaceArgs& surface = a->exaggerate.surface;
  cmd->add_flag("--surface", surface.surface,
                "Filter the body's surface instead of the joints (squash and stretch of the body "
                "itself; no IK): writes the surface over time (.pc2 or .npy, metres); runs in "
                "trajex-full");
  cmd->add_flag("--keep-volume", surface.keepVolume,
                "With --surface: restore every frame's volume by moving the surface along its "
                "normals");
  addChoiceOption<core::Skinning>(*cmd, "--skinning", surface.skinning,
                                  "With --surface: how the body is skinned before filtering");
  cmd->add_option("--mesh", surface.mesh,
                  "With --surface: the body's triangles on the first frame, as .obj (metres)");
  cmd->add_option("--age", surface.age,
                  "With --surface: the body of a child of this age (2 to 18 years)")
      ->check(CLI::Range(2.0, 99.0));
  cmd->add_option("-o,--output", a->output,
                  "Take to write: .bvh (the input's skeleton and channel layout) or .glb/.gltf "
                  "(glTF 2.0, in metres); with --surface, the surface: .pc2 (Point Cache 2, "
                  "Blender's Mesh Cache modifier) or .npy (frames x vertices x 3 float32)")
      ->required();
  addUnitsOption(*cmd, a->units, kTakeUnitsWhat);
  cmd->add_option("--report", a->report, "JSON report of the filter and the IK");
  return [a] {
    const ops::SurfaceArgs& s = a->exaggerate.surface;
    if (s.surface) return exaggerateSurface(*a);
    if (s.keepVolume || !s.mesh.empty() || s.age != 0)
      throw core::InputError(s.keepVolume      ? "--keep-volume"
                             : !s.mesh.empty() ? "--mesh"
                                               : "--age",
                             0, "applies to a surface exaggeration (--surface)");
    const core::OutputUnits units = takeUnits(parseUnits(a->units), a->output);
    const ops::ExaggerateRequest request = ops::exaggerateRequest(a->exaggerate);
    const core::io::Take take = ops::load(a->take);
    std::vector<std::string> inputs = ops::inputsOf(take);
    inputs.push_back(a->exaggerate.fit.targetsJson);
    ops::checkOutputs({output(a->output, core::io::OutputKind::Take, "--output"),
                       output(a->report, core::io::OutputKind::Report, "--report")},
                      inputs);
    const ops::ExaggerateResult r = ops::exaggerate(take, ops::positions(take), request);
    core::io::writeTake(a->output, r.skeleton, r.motion, unitsScale(units, r.skeleton));
    if (!a->report.empty()) {
      nlohmann::json report = ops::toJson(r.report, r.skeleton);
      report["output"] = ops::lengthOutputJson(a->output, units, r.skeleton.lengthUnit());
      core::io::writeFileAtomically(a->report, ops::dump(report));
    }
    fmt::print(
        "wrote {} ({} frames); bone-length change {:.2f} % before IK, {:.1e} after; tracking RMS "
        "{:.3g}\n",
        a->output, r.motion.frameCount(), 100 * r.report.ik.boneChangeBeforeIk,
        r.report.ik.ik.boneLengthError, r.report.ik.trackingRms);
    if (!r.report.ik.endPoints.empty()) {
      int reached = 0;
      double worst = 0;
      for (const ops::EndPointAfterIk& e : r.report.ik.endPoints) {
        reached += e.reached ? 1 : 0;
        worst = std::max(worst, e.errorMetres);
      }
      fmt::print("end points after IK: {} of {} within {:g} mm; largest miss {:.3g} mm\n", reached,
                 r.report.ik.endPoints.size(), 1e3 * ops::kEndPointToleranceMetres, 1e3 * worst);
    }
    if (r.report.ik.keepFeet)
      fmt::print("feet: skate {:.3g} m/s (input {:.3g}); fastest foot move {:.2f} x the input's\n",
                 r.report.ik.ik.footSkateResult * r.report.metresPerUnit,
                 r.report.ik.ik.footSkateInput * r.report.metresPerUnit,
                 r.report.ik.ik.footMoveOverInput);
    return 0;
  };
}

}  // namespace trajex::cli
