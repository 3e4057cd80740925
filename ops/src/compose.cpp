#include "trajex/ops/compose.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "trajex/core/error.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/limits.h"
#include "trajex/ops/load.h"
#include "trajex/ops/options.h"
#include "trajex/ops/retarget.h"

namespace trajex::ops {

namespace {

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Heading, offset and time offset baked into the take.
core::io::Take place(const core::io::Take& take, const scene::CharacterSpec& spec) {
  const core::Skeleton& s = take.skeleton;
  const core::Motion& m = take.motion;
  const int n = s.jointCount();
  const int shift = static_cast<int>(std::lround(spec.timeOffsetS * m.fps()));
  const int frames = std::max(1, m.frameCount() + shift);
  const Eigen::Isometry3d where = scene::placement(spec);
  const Eigen::Quaterniond heading(where.rotation());
  const Eigen::Vector3d offset = where.translation();
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(n) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int f = 0; f < frames; ++f) {
    // A delayed character holds its first pose; an early one starts part-way into its take.
    const int from = std::clamp(f - shift, 0, m.frameCount() - 1);
    for (int j = 0; j < n; ++j) {
      const std::size_t i = static_cast<std::size_t>(j) * frames + f;
      rotations[i] = m.localRotation(j, from);
      translations[i] = m.localTranslation(j, from);
      if (s.parent(j) < 0) {
        rotations[i] = heading * rotations[i];
        translations[i] = heading * translations[i] + offset;
      }
    }
  }
  core::io::Take out = take;
  out.motion = core::Motion::fromPose(s, m.frameTime(), rotations, translations);
  return out;
}

// Solves every contact: each joint pulled to the midpoint of the pair, blended in and out, then
// IK on each character that takes part.
void holdContacts(const scene::Scene& scene, std::vector<ComposedCharacter>& characters,
                  std::vector<ContactReport>& reports) {
  if (scene.contacts.empty()) return;
  auto indexOf = [&](const std::string& name) {
    for (std::size_t i = 0; i < characters.size(); ++i)
      if (characters[i].name == name) return static_cast<int>(i);
    return -1;
  };
  std::vector<core::Trajectories> positions;
  for (const ComposedCharacter& c : characters)
    positions.push_back(core::jointPositions(c.take.skeleton, c.take.motion));
  std::vector<core::Trajectories> targets = positions;
  std::vector<std::vector<double>> weights(characters.size());  // per character: frames × joints
  for (std::size_t i = 0; i < characters.size(); ++i)
    weights[i].assign(
        static_cast<std::size_t>(positions[i].frameCount()) * positions[i].jointCount(), 1.0);
  std::vector<char> involved(characters.size(), 0);
  struct Resolved {
    int a, ja, b, jb, first, last;
  };
  std::vector<Resolved> resolved;
  for (std::size_t k = 0; k < scene.contacts.size(); ++k) {
    const scene::ContactSpec& c = scene.contacts[k];
    const std::string where = "/contacts/" + std::to_string(k);
    const int a = indexOf(c.a), b = indexOf(c.b);
    const auto ja = characters[a].take.skeleton.find(c.jointA);
    const auto jb = characters[b].take.skeleton.find(c.jointB);
    if (!ja)
      throw core::InputError(scene.path, 0,
                             where + "/joint_a: '" + c.a + "' has no joint '" + c.jointA + "'");
    if (!jb)
      throw core::InputError(scene.path, 0,
                             where + "/joint_b: '" + c.b + "' has no joint '" + c.jointB + "'");
    const int frames = std::min(positions[a].frameCount(), positions[b].frameCount());
    const int last = c.last < 0 ? frames - 1 : std::min(c.last, frames - 1);
    if (c.first > last)
      throw core::InputError(scene.path, 0, where + "/frames: outside both characters' frames");
    const double fps = characters[a].take.motion.fps();
    const double ramp = std::max(1.0, c.blendS * fps);
    for (int f = c.first; f <= last; ++f) {
      const double alpha = std::min({1.0, (f - c.first + 1) / ramp, (last - f + 1) / ramp});
      const Eigen::Vector3d pa = positions[a].position(*ja, f);
      const Eigen::Vector3d pb = positions[b].position(*jb, f);
      const Eigen::Vector3d mid = 0.5 * (pa + pb);
      targets[a].setPosition(*ja, f, pa + alpha * (mid - pa));
      targets[b].setPosition(*jb, f, pb + alpha * (mid - pb));
      weights[a][static_cast<std::size_t>(f) * positions[a].jointCount() + *ja] =
          1 + alpha * (c.weight - 1);
      weights[b][static_cast<std::size_t>(f) * positions[b].jointCount() + *jb] =
          1 + alpha * (c.weight - 1);
    }
    involved[a] = involved[b] = 1;
    resolved.push_back({a, *ja, b, *jb, c.first, last});
  }
  for (std::size_t i = 0; i < characters.size(); ++i) {
    if (!involved[i]) continue;
    core::IkOptions ik;
    ik.frameWeights = weights[i];
    ik.keepFeet = true;
    core::IkResult solved =
        core::solveIk(characters[i].take.skeleton, characters[i].take.motion, targets[i], ik);
    characters[i].take.motion = std::move(solved.motion);
    characters[i].summary += "; held in contact";
  }
  for (std::size_t k = 0; k < resolved.size(); ++k) {
    const Resolved& r = resolved[k];
    const core::Trajectories pa =
        core::jointPositions(characters[r.a].take.skeleton, characters[r.a].take.motion);
    const core::Trajectories pb =
        core::jointPositions(characters[r.b].take.skeleton, characters[r.b].take.motion);
    ContactReport rep;
    rep.description = scene.contacts[k].a + "." + scene.contacts[k].jointA + " - " +
                      scene.contacts[k].b + "." + scene.contacts[k].jointB;
    int n = 0;
    for (int f = r.first; f <= r.last; ++f, ++n) {
      const double before =
          (positions[r.a].position(r.ja, f) - positions[r.b].position(r.jb, f)).norm();
      const double after = (pa.position(r.ja, f) - pb.position(r.jb, f)).norm();
      rep.gapBeforeMax = std::max(rep.gapBeforeMax, before);
      rep.gapAfterMax = std::max(rep.gapAfterMax, after);
      rep.gapBeforeMean += before;
      rep.gapAfterMean += after;
    }
    if (n) {
      rep.gapBeforeMean /= n;
      rep.gapAfterMean /= n;
    }
    reports.push_back(rep);
  }
}

}  // namespace

ExaggerateRequest exaggerateRequest(const scene::ExaggerateSpec& e, const std::string& where) {
  ExaggerateRequest r;
  r.keepFeet = e.keepFeet;
  if (!e.movesEndPoints()) {
    FilterRequest f;
    f.mode = e.mode;
    f.params.sigma = parseSigma(e.sigma, where + "/sigma");
    // A scene's amount 0 is the mode's default; modes without an amount ignore it.
    f.params.amount = e.amount > 0 && core::choiceRow(e.mode).takesAmount ? e.amount : std::nan("");
    r.filter = f;
    return r;
  }
  FitRequest fit;
  if (!e.sigma1.empty())
    fit.options.sigmaRange = core::SigmaRange{parseSigma(e.sigma1, where + "/sigma_range"),
                                              parseSigma(e.sigma2, where + "/sigma_range")};
  // Scenes stretch over one range; last −1 is the take's end (resolved by the operation).
  fit.ranges = {{e.first, e.last}};
  for (const auto& [name, p] : e.targets)
    fit.targets.push_back({name, {p[0], p[1], p[2]}, where + "/targets/" + name});
  if (e.targets.empty()) {
    fit.stretch = e.stretch;
    fit.joints = e.joints;
  }
  r.fit = fit;
  return r;
}

ComposeResult compose(const scene::Scene& scene, const std::function<bool(double)>& progress) {
  ComposeResult out;
  const double n = static_cast<double>(std::max<std::size_t>(1, scene.characters.size()));
  // Every take is read once, however many characters share it, and the whole scene's working
  // set is checked against the budget before any character is built.
  std::map<std::tuple<std::string, std::string, double>, core::io::Take> takes;
  double memory = 0;
  for (const scene::CharacterSpec& spec : scene.characters) {
    auto key = std::make_tuple(spec.file, spec.skeleton, spec.fps);
    auto found = takes.find(key);
    if (found == takes.end())
      found = takes.emplace(key, core::io::toBvh(load({spec.file, spec.skeleton, spec.fps}))).first;
    memory += workingSetBytes(found->second);
  }
  try {
    core::checkMemory(memory,
                      "the scene's " + std::to_string(scene.characters.size()) + " characters");
  } catch (const core::InputError& e) {
    throw e.within(scene.path);
  }
  for (std::size_t i = 0; i < scene.characters.size(); ++i) {
    if (progress && !progress(static_cast<double>(i) / n)) throw core::IkCancelled();
    const scene::CharacterSpec& spec = scene.characters[i];
    const std::string where = "/characters/" + std::to_string(i);
    core::io::Take take = takes.at(std::make_tuple(spec.file, spec.skeleton, spec.fps));
    ComposedCharacter c;
    c.name = spec.name;
    c.summary = spec.file;
    try {
      if (spec.retarget) {
        const scene::RetargetSpec& r = *spec.retarget;
        RetargetRequest request;
        request.age = r.age;
        request.height = r.height;
        request.method = r.method;
        request.velocityRatio = r.velocityRatio;
        RetargetResult result = retarget(take, request);
        take.skeleton = std::move(result.skeleton);
        take.motion = std::move(result.motion);
        c.summary += "; retargeted to a child of " + format(result.report.child.targetStature) +
                     " m (" + std::string(core::choiceName(r.method)) + ")";
      }
      c.source = take;
      c.sourcePositions = positions(take);
      if (spec.exaggerate) {
        const scene::ExaggerateSpec& e = *spec.exaggerate;
        ExaggerateRequest request = exaggerateRequest(e, where + "/exaggerate");
        if (request.fit && request.fit->ranges.front().last < 0)
          request.fit->ranges.front().last = take.motion.frameCount() - 1;
        if (progress)
          request.progress = [&](int done, int total) {
            return progress((static_cast<double>(i) + static_cast<double>(done) / total) / n);
          };
        ExaggerateResult result = exaggerate(take, c.sourcePositions, request);
        c.movedJoints.clear();
        if (result.report.fit)
          for (const auto& s : result.report.fit->segments)
            for (const auto& j : s.joints) c.movedJoints.push_back(j.fit.joint);
        take.skeleton = std::move(result.skeleton);
        take.motion = std::move(result.motion);
        c.targets = std::move(result.targets);
        c.exaggeration = std::move(result.report);
        if (e.movesEndPoints()) {
          int reached = 0;
          double worst = 0;
          for (const EndPointAfterIk& p : c.exaggeration->ik.endPoints) {
            reached += p.reached ? 1 : 0;
            worst = std::max(worst, p.errorMetres);
          }
          c.summary += "; end points moved (IK: " + std::to_string(reached) + " of " +
                       std::to_string(c.exaggeration->ik.endPoints.size()) + " within 1 mm, " +
                       "largest miss " + format(1e3 * worst) + " mm)";
        } else {
          c.summary += "; exaggerated (" + std::string(core::choiceName(e.mode)) + ", sigma " +
                       e.sigma + ")";
        }
      }
    } catch (const core::IkCancelled&) {
      throw;
    } catch (const core::InputError& ex) {
      // Name the character in the scene; a file's own error (with its line) stays as it is.
      if (ex.line() > 0) throw;
      throw core::InputError(scene.path, 0, where + ": " + ex.what());
    }
    c.placement = scene::placement(spec);
    c.take = place(take, spec);
    out.characters.push_back(std::move(c));
  }
  holdContacts(scene, out.characters, out.contacts);
  return out;
}

}  // namespace trajex::ops
