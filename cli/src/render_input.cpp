#include "render_input.h"

#include "common.h"
#include "trajex/body/body_builder.h"
#include "trajex/core/error.h"
#include "trajex/ops/options.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/palette.h"
#include "trajex/vis/scene_view.h"

namespace trajex::cli {

void addRenderInputOptions(CLI::App& cmd, RenderInputArgs& a) {
  addTakeOptions(cmd, a.take);
  cmd.add_option("--add", a.more, "Another take to show beside the first (repeatable)");
  cmd.add_option("--joints", a.joints,
                 "Joints whose trajectories are drawn, comma-separated (default: hands and feet)");
  addFilterOptions(cmd, a.filter, "Filter the whole take first:", false);
  cmd.add_option("--stretch", a.stretch,
                 "Stretch the --joints' end points K times their chord over --stretch-frames")
      ->check(finiteNumber());
  cmd.add_option("--stretch-frames", a.stretchFrames, "Frames a:b of the stretch (0-based)");
  cmd.add_flag("--ik", a.ik, "Put the skeleton back together with IK after filtering");
}

ops::ShowRequest showRequest(const RenderInputArgs& a) {
  ops::ShowRequest r;
  r.take = a.take;
  r.more = a.more;
  r.joints = ops::splitList(a.joints);
  if (!a.filter.mode.empty()) r.filter = filterRequest(a.filter);
  r.stretch = a.stretch;
  if (!a.stretchFrames.empty())
    r.stretchRanges = ops::parseFrameRanges(a.stretchFrames, "--stretch-frames");
  r.ik = a.ik;
  r.surface = a.surface;
  r.keepVolume = a.keepVolume;
  if (a.keepVolume && !a.surface)
    throw core::InputError("--keep-volume", 0, "applies to a surface exaggeration (--surface)");
  return r;
}

std::pair<int, int> parseSizeOption(const std::string& text) {
  try {
    return vis::parseSize(text);
  } catch (const core::InputError& e) {
    throw e.within("--size");
  }
}

ShowOptions parseShowOption(const std::string& list) {
  ShowOptions show;
  bool skeleton = false;
  for (const std::string& item : ops::splitList(list)) {
    if (item == "trajectories")
      show.trajectories = true;
    else if (item == "ghosts")
      show.ghosts = true;
    else if (item == "labels")
      show.labels = true;
    else if (item == "body")
      show.body = true;
    else if (item == "skeleton")
      skeleton = true;
    else
      throw core::InputError(
          "--show", 0,
          "unknown item '" + item + "'; expected trajectories, ghosts, labels, body or skeleton");
  }
  show.skeleton = !show.body || skeleton;
  return show;
}

void buildRenderScene(vis::SceneView& view, const ops::ShowInput& input, const ShowOptions& show) {
  for (const ops::ShownCharacter& c : input.characters) {
    const int index = view.addCharacter(vis::characterInput(c.name, c.skeleton, c.shown));
    if (show.body) {
      body::BodyShape shape;
      shape.ageYears = c.ageYears;
      shape.frame = c.firstFrame;
      auto mesh = std::make_shared<const core::BodyMesh>(body::buildBody(c.skeleton, shape));
      const double scale = c.skeleton.lengthUnit().metresPerUnit / c.metresPerUnit;
      std::shared_ptr<const core::SurfaceSequence> surface;
      if (c.surfaceFilter)
        surface = std::make_shared<const core::SurfaceSequence>(
            core::exaggerateBodySurface(*mesh, c.shown, *c.surfaceFilter, show.skinning, scale));
      view.addBody(index, std::move(mesh), scale, show.skinning, std::move(surface));
    }
    view.setSkeletonVisible(index, show.skeleton);
    if (show.trajectories)
      for (const std::string& name : c.trajectoryJoints) {
        if (c.original)
          if (const auto j = c.originalSkeleton.find(name))
            view.addTrajectory(index, *j, *c.original, c.pathFirst, c.pathLast,
                               vis::TrajectoryStyle::Original);
        if (const auto j = c.skeleton.find(name))
          view.addTrajectory(index, *j, c.shown, c.pathFirst, c.pathLast,
                             vis::TrajectoryStyle::Modified);
      }
    if (show.ghosts) {
      // As in the exaggeration paper's figure: where the motion starts, in blue, and where the
      // modified motion ends, in red.
      view.addGhost(index, c.shown, c.pathFirst, vis::kStartGhost);
      view.addGhost(index, c.shown, c.pathLast, vis::kEndGhost);
    }
    view.addMarkers(c.targets, vis::kTargetMarker);
  }
  view.setJointLabels(show.labels);
}

}  // namespace trajex::cli
