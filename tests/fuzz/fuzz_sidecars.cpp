// Fuzz entry points for the small files read beside a take: scenes, end-point targets, label
// CSVs and trajex's own segment CSVs.

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_targets.h"
#include "trajex/core/error.h"
#include "trajex/ops/options.h"
#include "trajex/scene/scene.h"
#include "trajex/segmentation/segments_io.h"

namespace trajex::fuzz {

namespace {

namespace fs = std::filesystem;

// Absolute, so that resolving and relativising paths never depends on the working folder.
constexpr const char* kScenePath = "/fuzz/scene.json";
constexpr const char* kOtherScenePath = "/elsewhere/scene.json";

std::string asString(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A broken invariant: escapes the entry point, so libFuzzer and the replay test report it.
void require(bool holds, const std::string& what) {
  if (!holds) throw std::logic_error(what);
}

bool samePath(const std::string& a, const std::string& b) {
  return fs::path(a).lexically_normal() == fs::path(b).lexically_normal();
}

// Everything a scene says, file paths compared as the same place however they are spelled.
void requireSameScene(const scene::Scene& a, const scene::Scene& b) {
  require(a.characters.size() == b.characters.size(), "character count changed");
  for (std::size_t i = 0; i < a.characters.size(); ++i) {
    const scene::CharacterSpec& x = a.characters[i];
    const scene::CharacterSpec& y = b.characters[i];
    const std::string where = "character " + std::to_string(i) + ": ";
    require(x.name == y.name, where + "name changed");
    require(samePath(x.file, y.file), where + "file changed: " + x.file + " -> " + y.file);
    require(x.skeleton.empty() == y.skeleton.empty() && samePath(x.skeleton, y.skeleton),
            where + "skeleton changed");
    require(x.fps == y.fps && x.offset == y.offset && x.headingDeg == y.headingDeg &&
                x.timeOffsetS == y.timeOffsetS,
            where + "placement or frame rate changed");
    require(x.retarget.has_value() == y.retarget.has_value(), where + "retarget lost or added");
    if (x.retarget)
      require(x.retarget->to == y.retarget->to && x.retarget->age == y.retarget->age &&
                  x.retarget->height == y.retarget->height &&
                  x.retarget->method == y.retarget->method &&
                  x.retarget->velocityRatio == y.retarget->velocityRatio,
              where + "retarget changed");
    require(x.exaggerate.has_value() == y.exaggerate.has_value(),
            where + "exaggerate lost or added");
    if (x.exaggerate) {
      const scene::ExaggerateSpec& e = *x.exaggerate;
      const scene::ExaggerateSpec& f = *y.exaggerate;
      require(e.amount == f.amount && e.sigma == f.sigma && e.mode == f.mode &&
                  e.keepFeet == f.keepFeet && e.stretch == f.stretch && e.joints == f.joints &&
                  e.first == f.first && e.last == f.last && e.targets == f.targets &&
                  e.sigma1 == f.sigma1 && e.sigma2 == f.sigma2,
              where + "exaggerate changed");
    }
  }
  require(a.contacts.size() == b.contacts.size(), "contact count changed");
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    const scene::ContactSpec& x = a.contacts[i];
    const scene::ContactSpec& y = b.contacts[i];
    require(x.a == y.a && x.jointA == y.jointA && x.b == y.b && x.jointB == y.jointB &&
                x.first == y.first && x.last == y.last && x.weight == y.weight &&
                x.blendS == y.blendS,
            "contact " + std::to_string(i) + " changed");
  }
}

// What trajex does with read cuts next: the plot turns them into segments scored by a cue with
// one value a frame (of a take as long as the file says; longer ones are not worth the memory).
void exerciseCuts(const std::vector<int>& cuts, int frames) {
  for (std::size_t i = 1; i < cuts.size(); ++i) require(cuts[i - 1] <= cuts[i], "cuts unsorted");
  segmentation::Cue cue{"fuzz", {}};
  if (frames <= 1'000'000) cue.values.assign(static_cast<std::size_t>(std::max(frames, 0)), 1.0);
  (void)segmentation::segmentsFromCuts(cuts, frames, cue);
}

}  // namespace

int fuzzScene(const std::uint8_t* data, std::size_t size) {
  scene::Scene read;
  try {
    read = scene::parseScene(asString(data, size), kScenePath);
  } catch (const core::InputError&) {
    return 0;
  }
  // A scene trajex accepted must read back the same when written beside itself (paths stay
  // relative) and elsewhere (paths become absolute); any error here is a bug.
  for (const char* where : {kScenePath, kOtherScenePath}) {
    const std::string text = scene::formatScene(read, where);
    const scene::Scene back = scene::parseScene(text, where);
    requireSameScene(read, back);
    require(scene::formatScene(back, where) == text, "writing the scene again changed it");
  }
  return 0;
}

int fuzzTargets(const std::uint8_t* data, std::size_t size) {
  const std::string text = asString(data, size);
  try {
    (void)ops::parseTargets(text, "/fuzz/targets.json");
  } catch (const core::InputError&) {
  }
  // The same bytes as --target values, one a line.
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    try {
      (void)ops::parseTarget(text.substr(start, end - start), "--target");
    } catch (const core::InputError&) {
    }
    start = end + 1;
  }
  return 0;
}

int fuzzLabels(const std::uint8_t* data, std::size_t size) {
  const std::string text = asString(data, size);
  // The trial the first row names (as a user would ask for it) and one the file may not have.
  std::vector<std::string> trials{"86_01"};
  if (const std::size_t line = text.find('\n'); line != std::string::npos)
    trials.push_back(text.substr(line + 1, text.find_first_of(",\n", line + 1) - line - 1));
  for (const std::string& trial : trials) {
    try {
      int frames = 0;
      const std::vector<int> cuts =
          segmentation::parseTruthCuts(text, "/fuzz/labels.csv", trial, &frames);
      exerciseCuts(cuts, frames);
    } catch (const core::InputError&) {
    }
  }
  return 0;
}

int fuzzSegments(const std::uint8_t* data, std::size_t size) {
  try {
    int frames = 0;
    const std::vector<int> cuts =
        segmentation::parsePredictedCuts(asString(data, size), "/fuzz/segments.csv", &frames);
    exerciseCuts(cuts, frames);
  } catch (const core::InputError&) {
  }
  return 0;
}

}  // namespace trajex::fuzz
