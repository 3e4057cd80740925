#pragma once

// The immutable skeleton: joints in depth-first order (every parent index is smaller than its
// child's), each with a rest offset, the channels that animate it and an optional end site.
//
// Local transform of joint j on a frame, shared by BVH and ASF/AMC:
//     translation  T_j = offset_j                       (no translation channels), or
//                  T_j = offset_j with each channel axis replaced by its value   (BVH), or
//                  T_j = offset_j + axis_j · t                                   (ASF)
//                  plus, for ASF bones, l_parent · lengthDirection_parent (the parent's `l` dof)
//     rotation     Q_j = axis_j · E_j · axis_j⁻¹, E_j the Euler rotation of j's rotation channels
// and world position p_j = p_parent + W_parent · T_j, world rotation W_j = W_parent · Q_j.
// For BVH axis_j is the identity. For ASF it is the bone's `axis` (the C matrix of the Acclaim
// format), offsets are the parent bone's direction × length and a joint sits at the *start* of
// its bone, so an ASF bone's end is its child joint or its end site.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "trajex/core/rotation.h"

namespace trajex::core {

enum class Channel : std::uint8_t {
  Xposition,
  Yposition,
  Zposition,
  Xrotation,
  Yrotation,
  Zrotation,
  Length,  // ASF `l`: lengthens the bone, moving every child joint along the bone's direction
};

bool isRotation(Channel c);
bool isTranslation(Channel c);
int channelAxis(Channel c);               // 0, 1, 2 for X, Y, Z channels; -1 for Length
std::string_view channelName(Channel c);  // BVH spelling ("Xposition"), "length" for Length

// How a joint's channel values are read; see the header comment.
enum class ChannelConvention : std::uint8_t {
  // BVH: rotation channels are listed in matrix order (the first is outermost); a translation
  // channel's value replaces that component of the offset.
  Bvh,
  // ASF/AMC: rotation dofs are listed in the order they are applied (the first is innermost);
  // translation dofs are added to the offset through the bone axis.
  Asf,
};

enum class AngleUnit : std::uint8_t { Degrees, Radians };

struct ChannelLimit {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool bounded() const {
    return lo > -std::numeric_limits<double>::infinity() ||
           hi < std::numeric_limits<double>::infinity();
  }
};

struct Joint {
  std::string name;
  int parent = -1;  // -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;     // in file order
  std::vector<ChannelLimit> limits;  // empty, or one per channel (raw channel units)
  Eigen::Quaterniond axis = Eigen::Quaterniond::Identity();
  ChannelConvention convention = ChannelConvention::Bvh;
  Eigen::Vector3d lengthDirection = Eigen::Vector3d::Zero();  // unit, for a Length channel
  std::optional<Eigen::Vector3d> endSite;                     // offset of the end point
  // Matrix-order rotation axes; when empty they follow the channel order and the convention.
  // ASF roots set it from their `axis` line, which may differ from their `order` line.
  std::optional<EulerOrder> rotationOrder;
};

// Where the length unit is known (ASF `:units length`) or was guessed from the rest stature.
struct LengthUnit {
  double metresPerUnit = 1.0;
  bool known = false;
  std::string
      description;  // e.g. "inches x 0.45 (ASF :units length 0.45)", "centimetres (guessed)"
};

class Skeleton {
 public:
  Skeleton() = default;
  // Validates and freezes the joints; throws InputError on a structural problem
  // (readers turn that into an InputError with a file and line before it gets here).
  Skeleton(std::vector<Joint> joints, LengthUnit unit, AngleUnit angleUnit);

  int jointCount() const { return static_cast<int>(joints_.size()); }
  int channelCount() const { return channelCount_; }
  const Joint& joint(int j) const { return joints_[j]; }
  std::span<const Joint> joints() const { return joints_; }
  std::span<const int> parents() const { return parents_; }
  int parent(int j) const { return parents_[j]; }
  const std::string& name(int j) const { return joints_[j].name; }
  std::optional<int> find(std::string_view name) const;
  int channelOffset(int j) const { return channelOffsets_[j]; }  // first column in a frame
  std::vector<int> children(int j) const;
  std::vector<int> roots() const;
  int endSiteCount() const;
  bool isLeaf(int j) const;

  const LengthUnit& lengthUnit() const { return unit_; }
  AngleUnit angleUnit() const { return angleUnit_; }
  double toRadians(double raw) const {
    return angleUnit_ == AngleUnit::Degrees ? degToRad(raw) : raw;
  }

  // Matrix-order rotation axes of joint j (see rotation.h). Axes without a channel have angle 0.
  const EulerOrder& rotationOrder(int j) const { return rotationOrders_[j]; }
  // For each of the three rotationOrder(j) axes, the channel index within joint j or -1.
  const std::array<int, 3>& rotationChannels(int j) const { return rotationChannels_[j]; }
  int rotationChannelCount(int j) const { return rotationCounts_[j]; }
  // True when joint j's translation changes over time (translation channels, or a parent
  // with a Length channel).
  bool hasAnimatedTranslation(int j) const { return animatedTranslation_[j]; }

  // A skeleton is BVH-writable when every joint follows the BVH convention with 0 or 3
  // rotation channels, an identity axis and no Length channel.
  bool isBvhCompatible() const;

  // Total length of the rest pose along the vertical (y) axis, in file units.
  double restHeight() const;

 private:
  std::vector<Joint> joints_;
  std::vector<int> parents_;
  std::vector<int> channelOffsets_;
  std::vector<EulerOrder> rotationOrders_;
  std::vector<int> rotationCounts_;
  std::vector<std::array<int, 3>> rotationChannels_;
  std::vector<char> animatedTranslation_;
  std::unordered_map<std::string, int> byName_;
  int channelCount_ = 0;
  LengthUnit unit_;
  AngleUnit angleUnit_ = AngleUnit::Degrees;
};

// Known and guessed length units: the candidate scale (metres, centimetres, millimetres,
// inches, CMU's inches × 0.45) that makes the rest pose closest to a 1.7 m human.
LengthUnit guessLengthUnit(double restHeightInFileUnits);

}  // namespace trajex::core
