#include <fmt/core.h>

#include <filesystem>

#include "commands.h"
#include "common.h"
#include "image_output.h"
#include "render_input.h"
#include "trajex/core/error.h"
#include "trajex/ops/options.h"
#include "trajex/vis/display.h"
#include "trajex/vis/offscreen.h"
#include "trajex/vis/scene_view.h"

namespace trajex::cli {

namespace {
struct RenderArgs {
  RenderInputArgs input;
  int frame = -1;
  double time = -1;
  std::string frames;
  double videoFps = 0;
  std::string size = "1280x720";
  std::string show;
  std::string skinning = "dual-quaternion";
  std::string output;
  CompareOptions compare;
};

}  // namespace

Action addRenderCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", kRenderDescription);
  auto a = std::make_shared<RenderArgs>();
  addRenderInputOptions(*cmd, a->input);
  auto* frame =
      cmd->add_option("--frame", a->frame, "Frame to render (0-based)")->check(nonNegativeNumber());
  auto* time =
      cmd->add_option("--time", a->time, "Time to render, seconds")->check(nonNegativeNumber());
  auto* frames = cmd->add_option("--frames", a->frames,
                                 "Frame range a:b (0-based, inclusive) to a video or PNG folder");
  frame->excludes(time)->excludes(frames);
  time->excludes(frames);
  cmd->add_option("--video-fps", a->videoFps,
                  "Frames per second of the video (default: the take's)")
      ->check(positiveNumber());
  cmd->add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--show", a->show,
                  "Comma-separated: trajectories, ghosts, labels, body (a skinned body around "
                  "each character; with skeleton to see its stick figure too)");
  addChoiceOption<core::Skinning>(*cmd, "--skinning", a->skinning,
                                  "How a body follows its joints (--show body)")
      ->capture_default_str();
  cmd->add_flag("--surface", a->input.surface,
                "With --show body and --mode: filter the body's surface instead of the joints "
                "(the body itself squashes and stretches; as exaggerate --surface)");
  cmd->add_flag("--keep-volume", a->input.keepVolume,
                "With --surface: restore every frame's volume (moving the surface along its "
                "normals)");
  addImageOutputOptions(*cmd, a->output, a->compare,
                        "PNG for one frame; a video (.mp4 H.264, .webm VP9, .ogv Theora) or a "
                        "folder of PNGs for --frames");
  return [a] {
    const auto [width, height] = parseSizeOption(a->size);
    ShowOptions show = parseShowOption(a->show);
    show.skinning = core::parseChoice<core::Skinning>(a->skinning, "--skinning");
    if (a->input.surface && !show.body)
      throw core::InputError("--surface", 0, "draws the body's surface: add --show body");
    const bool range = !a->frames.empty();
    // A range goes to a video when the output's extension names a video format.
    bool video = false;
    for (const core::io::WriterRow& w : core::io::kWriters)
      video = video || (range && w.kind == core::io::OutputKind::Video &&
                        w.extension == core::io::extensionOf(a->output));
    // One frame is a PNG; a range is a video or a folder of PNGs.
    std::vector<ops::Output> outputs;
    if (!range || video)
      outputs.push_back(output(a->output,
                               video ? core::io::OutputKind::Video : core::io::OutputKind::Image,
                               "--output"));
    const ops::ShowRequest request = showRequest(a->input);
    // The output's format is checked before anything is computed; its inputs once known.
    ops::checkOutputs(outputs, {a->input.take.file, a->input.take.skeleton});
    if (video) vis::VideoWriter::check(a->output, "--output");
    const ops::ShowInput input = ops::showInput(request);
    ops::checkOutputs(outputs, input.inputPaths);
    const int frameCount = input.frameCount();
    int first = 0, last = 0;
    if (range) {
      const auto ranges = ops::parseFrameRanges(a->frames, "--frames");
      if (ranges.size() != 1) throw core::InputError("--frames", 0, "give one range a:b");
      ops::checkFrameRanges(ranges, frameCount, "--frames");
      first = ranges[0].first;
      last = ranges[0].last;
    } else if (a->time >= 0) {
      first = last = static_cast<int>(std::lround(a->time / input.frameTime));
    } else if (a->frame >= 0) {
      first = last = a->frame;
    } else {
      throw core::InputError("render", 0, "choose --frame N, --time T or --frames a:b");
    }
    if (last >= frameCount)
      throw core::InputError(
          range ? "--frames" : (a->time >= 0 ? "--time" : "--frame"), 0,
          fmt::format("the take has {} frames (0 to {})", frameCount, frameCount - 1));
    if (range && !a->compare.baseline.empty())
      throw core::InputError("--compare", 0,
                             "compares one image, not --frames: give --frame or --time");

    try {
      vis::OffscreenWindow window(width, height);
      vis::SceneView view;
      buildRenderScene(view, input, show);
      window.show(view.renderer());
      // The camera frames what the whole output shows, so a video does not jump.
      view.frameCamera(first, last, window.aspect());
      if (!range) {
        view.setFrame(first);
        return writeImageOutput(a->output, a->compare, window.capture(), input.inputPaths,
                                fmt::format("{}x{}, frame {}", width, height, first));
      }
      if (video) {
        // The video plays in real time: at its own rate it shows the take's frame nearest each
        // of its frame times.
        const double videoFps = a->videoFps > 0 ? a->videoFps : 1 / input.frameTime;
        vis::VideoWriter writer(a->output, videoFps);
        if (core::io::extensionOf(a->output) != ".ogv" && (width % 2 || height % 2))
          fmt::print(stderr,
                     "trajex: note: {}x{} is encoded as {}x{} (H.264 and VP9 in 4:2:0 take even "
                     "sizes; the last column or bottom row is left out)\n",
                     width, height, width & ~1, height & ~1);
        for (int f : ops::videoFrames(first, last, input.frameTime, videoFps)) {
          view.setFrame(f);
          writer.add(window.capture());
        }
        writer.finish();
        fmt::print("wrote {} ({} frames, {}x{})\n", a->output, writer.frames(), width, height);
        return 0;
      }
      std::error_code ec;
      std::filesystem::create_directories(a->output, ec);
      if (ec) throw core::InputError(a->output, 0, "cannot create the folder: " + ec.message());
      for (int f = first; f <= last; ++f) {
        view.setFrame(f);
        vis::writePng(
            (std::filesystem::path(a->output) / fmt::format("frame_{:05}.png", f)).string(),
            window.capture());
      }
      fmt::print("wrote {} PNGs to {} (frame_{:05}.png ...)\n", last - first + 1, a->output, first);
      return 0;
    } catch (const vis::NoDisplayError& e) {
      throw core::InputError("render", 0, e.what());
    }
  };
}

}  // namespace trajex::cli
