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

// How well a contact holds: the distance between the two joints over its frames.
struct ContactReport {
  std::string description;
  double gapBeforeMax = 0, gapBeforeMean = 0;  // placed characters, before the contact IK
  double gapAfterMax = 0, gapAfterMean = 0;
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
