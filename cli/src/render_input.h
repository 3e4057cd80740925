#pragma once

// The options `trajex render` and `trajex plot` share for what they show, read into an
// ops::ShowRequest, and the scene the offscreen window draws from ops::showInput's result.

#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <vector>

#include "common.h"
#include "fit_options.h"
#include "trajex/core/body.h"
#include "trajex/ops/show.h"

namespace trajex::vis {
class SceneView;
}

namespace trajex::cli {

struct RenderInputArgs {
  ops::LoadRequest take;          // FILE: a take, or a scene .json
  std::vector<std::string> more;  // --add: more takes beside the first
  std::string joints;             // trajectories of these joints (default: the hands and feet)
  FilterArgs filter;              // --mode seed | cartoon, --sigma, --amount
  double stretch = std::numeric_limits<double>::quiet_NaN();  // end-point stretch K
  std::string stretchFrames;                                  // over frames a:b
  bool ik = false;
  bool surface = false;     // render --surface: the filter exaggerates the body's surface
  bool keepVolume = false;  // render --keep-volume
};
void addRenderInputOptions(CLI::App& command, RenderInputArgs& args);
ops::ShowRequest showRequest(const RenderInputArgs& args);

// --size WIDTHxHEIGHT, or an InputError naming the option.
std::pair<int, int> parseSizeOption(const std::string& text);

struct ShowOptions {
  bool trajectories = false, ghosts = false, labels = false;
  bool body = false;     // a skinned body around each character (trajex::body)
  bool skeleton = true;  // the stick figure (drawn inside a body only when asked for)
  core::Skinning skinning = core::Skinning::DualQuaternion;
};
// What `--show` lists (trajectories, ghosts, labels, body, skeleton), as ShowOptions: with body
// the skeleton is drawn only when it is listed too. InputError naming --show otherwise.
ShowOptions parseShowOption(const std::string& list);
void buildRenderScene(vis::SceneView& view, const ops::ShowInput& input, const ShowOptions& show);

}  // namespace trajex::cli
