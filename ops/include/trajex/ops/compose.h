#pragma once

// Scenes of several characters (the scene module reads, validates and writes the files): each
// character's take retargeted and exaggerated, placed, and held in contact with others.

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "trajex/core/io/take.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/scene/scene.h"

namespace trajex::ops {

struct ComposedCharacter {
  std::string name;
  core::io::Take take;  // BVH layout, placed in the scene (heading, offset, time offset baked in)
  std::string summary;  // what was done to it, one line
  // Before the exaggeration (after any retargeting), in the BVH layout and not placed: what
  // plots compare with and what the desktop application draws see-through over the result.
  core::io::Take source;
  core::Trajectories sourcePositions;
  // The trajectories the exaggeration's IK followed (not placed), and its report.
  std::optional<core::Trajectories> targets;
  std::optional<ExaggerateReport> exaggeration;
  std::vector<int> movedJoints;  // joints whose end points the exaggeration set
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
};

// The distance between the two joints of a contact over some frames, in file units.
struct GapStats {
  int frames = 0;
  double max = 0, mean = 0;
};

// How well a contact holds. The held frames are the contact's own range [first, last]: full
// weight, both joints pulled to one shared point on every frame. The blend lies outside it,
// [blendInFirst, first − 1] ramping the pull in and [last + 1, blendOutLast] ramping it out
// (smoothstep), clamped at the ends of the take; a side without blend frames has
// blendInFirst == first or blendOutLast == last. Frames are 0-based.
struct ContactReport {
  std::string description;
  int first = 0, last = 0;
  int blendInFirst = 0, blendOutLast = 0;
  double metresPerUnit = 1.0;     // of character a's skeleton (the scene's length unit)
  std::string unit;               // how that unit is known, e.g. "CMU units ... (guessed ...)"
  double toleranceMetres = 0.01;  // the held gap the IK passes aim under
  GapStats before;                // held frames, placed characters before the contact IK
  GapStats held;                  // held frames, after
  GapStats blend;                 // blend frames (both sides), after; frames 0 when there are none
  int ikPasses = 0;               // IK passes run (each re-aims the targets by the remaining gap)
  bool within = false;            // held.max ≤ toleranceMetres
};

struct ComposeResult {
  std::vector<ComposedCharacter> characters;
  std::vector<ContactReport> contacts;
};

// The exaggeration a scene character asks for, as a request (its JSON path in errors).
ExaggerateRequest exaggerateRequest(const scene::ExaggerateSpec& spec, const std::string& where);

// `progress`, when given, is called with the fraction done (0..1), possibly from worker
// threads; returning false stops the build (core::IkCancelled).
ComposeResult compose(const scene::Scene& scene, const std::function<bool(double)>& progress = {});

}  // namespace trajex::ops
