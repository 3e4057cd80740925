#include "trajex/core/skeleton.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trajex/core/error.h"
#include "trajex/core/limits.h"

namespace trajex::core {

bool isRotation(Channel c) {
  return c == Channel::Xrotation || c == Channel::Yrotation || c == Channel::Zrotation;
}

bool isTranslation(Channel c) {
  return c == Channel::Xposition || c == Channel::Yposition || c == Channel::Zposition;
}

int channelAxis(Channel c) {
  switch (c) {
    case Channel::Xposition:
    case Channel::Xrotation:
      return 0;
    case Channel::Yposition:
    case Channel::Yrotation:
      return 1;
    case Channel::Zposition:
    case Channel::Zrotation:
      return 2;
    case Channel::Length:
      return -1;
  }
  return -1;
}

std::string_view channelName(Channel c) {
  switch (c) {
    case Channel::Xposition:
      return "Xposition";
    case Channel::Yposition:
      return "Yposition";
    case Channel::Zposition:
      return "Zposition";
    case Channel::Xrotation:
      return "Xrotation";
    case Channel::Yrotation:
      return "Yrotation";
    case Channel::Zrotation:
      return "Zrotation";
    case Channel::Length:
      return "length";
  }
  return "?";
}

Skeleton::Skeleton(std::vector<Joint> joints, LengthUnit unit, AngleUnit angleUnit)
    : joints_(std::move(joints)), unit_(std::move(unit)), angleUnit_(angleUnit) {
  if (joints_.empty()) throw InputError("a skeleton needs at least one joint");
  if (joints_.size() > static_cast<std::size_t>(kMaxJoints))
    throw InputError("more than " + std::to_string(kMaxJoints) + " joints");
  const int n = jointCount();
  std::vector<int> depth(n, 0);
  parents_.resize(n);
  channelOffsets_.resize(n);
  rotationOrders_.resize(n);
  rotationCounts_.resize(n);
  rotationChannels_.resize(n);
  animatedTranslation_.assign(n, 0);
  for (int j = 0; j < n; ++j) {
    Joint& joint = joints_[j];
    if (joint.name.empty()) throw InputError("joint " + std::to_string(j) + " has no name");
    if (joint.parent < -1 || joint.parent >= j)
      throw InputError("joint '" + joint.name + "' must come after its parent");
    if (!byName_.emplace(joint.name, j).second)
      throw InputError("joint name '" + joint.name + "' is used twice");
    if (!joint.offset.allFinite() || (joint.endSite && !joint.endSite->allFinite()))
      throw InputError("joint '" + joint.name + "' has a non-finite offset");
    if (!joint.limits.empty() && joint.limits.size() != joint.channels.size())
      throw InputError("joint '" + joint.name + "' needs one limit per channel");
    joint.axis.normalize();
    parents_[j] = joint.parent;
    if (joint.parent >= 0 && (depth[j] = depth[joint.parent] + 1) >= kMaxDepth)
      throw InputError("joint '" + joint.name + "' is nested more than " +
                       std::to_string(kMaxDepth) + " deep");
    channelOffsets_[j] = channelCount_;
    channelCount_ += static_cast<int>(joint.channels.size());

    std::vector<Channel> seen;
    std::vector<int> rotationIndices;
    for (int c = 0; c < static_cast<int>(joint.channels.size()); ++c) {
      const Channel ch = joint.channels[c];
      if (std::find(seen.begin(), seen.end(), ch) != seen.end())
        throw InputError("joint '" + joint.name + "' repeats channel " +
                         std::string(channelName(ch)));
      seen.push_back(ch);
      if (isRotation(ch)) rotationIndices.push_back(c);
      if (isTranslation(ch)) animatedTranslation_[j] = 1;
      if (ch == Channel::Length) {
        if (joint.convention != ChannelConvention::Asf)
          throw InputError("joint '" + joint.name + "': length channels are ASF only");
        if (joint.lengthDirection.norm() < 1e-12)
          throw InputError("joint '" + joint.name + "': length channel needs a direction");
      }
    }
    if (joint.convention == ChannelConvention::Asf)
      std::reverse(rotationIndices.begin(), rotationIndices.end());

    EulerOrder order;
    if (joint.rotationOrder) {
      if (!joint.rotationOrder->valid())
        throw InputError("joint '" + joint.name + "' has an invalid rotation order");
      order = *joint.rotationOrder;
    } else {
      std::array<bool, 3> used{false, false, false};
      int m = 0;
      for (int c : rotationIndices) {
        const int a = channelAxis(joint.channels[c]);
        order.axes[m++] = static_cast<Axis>(a);
        used[a] = true;
      }
      for (int a = 0; a < 3; ++a)
        if (!used[a]) order.axes[m++] = static_cast<Axis>(a);
    }
    std::array<int, 3> slots{-1, -1, -1};
    for (int m = 0; m < 3; ++m)
      for (int c : rotationIndices)
        if (channelAxis(joint.channels[c]) == static_cast<int>(order.axes[m])) slots[m] = c;
    rotationCounts_[j] = static_cast<int>(rotationIndices.size());
    rotationOrders_[j] = order;
    rotationChannels_[j] = slots;
  }
  for (int j = 0; j < n; ++j) {
    const int p = parents_[j];
    if (p >= 0) {
      const auto& pc = joints_[p].channels;
      if (std::find(pc.begin(), pc.end(), Channel::Length) != pc.end()) animatedTranslation_[j] = 1;
    }
  }
}

std::optional<int> Skeleton::find(std::string_view name) const {
  auto it = byName_.find(std::string(name));
  if (it == byName_.end()) return std::nullopt;
  return it->second;
}

std::vector<int> Skeleton::children(int j) const {
  std::vector<int> out;
  for (int c = j + 1; c < jointCount(); ++c)
    if (parents_[c] == j) out.push_back(c);
  return out;
}

std::vector<int> Skeleton::roots() const {
  std::vector<int> out;
  for (int j = 0; j < jointCount(); ++j)
    if (parents_[j] < 0) out.push_back(j);
  return out;
}

int Skeleton::endSiteCount() const {
  return static_cast<int>(std::count_if(joints_.begin(), joints_.end(),
                                        [](const Joint& j) { return j.endSite.has_value(); }));
}

bool Skeleton::isLeaf(int j) const {
  return std::find(parents_.begin() + j + 1, parents_.end(), j) == parents_.end();
}

bool Skeleton::isBvhCompatible() const {
  for (int j = 0; j < jointCount(); ++j) {
    const Joint& joint = joints_[j];
    if (joint.convention != ChannelConvention::Bvh || joint.rotationOrder) return false;
    if (rotationCounts_[j] != 0 && rotationCounts_[j] != 3) return false;
    if (!joint.axis.isApprox(Eigen::Quaterniond::Identity(), 1e-15)) return false;
    for (Channel c : joint.channels)
      if (c == Channel::Length) return false;
  }
  return true;
}

double Skeleton::restHeight() const {
  std::vector<Eigen::Vector3d> rest(jointCount());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int j = 0; j < jointCount(); ++j) {
    rest[j] = (parents_[j] >= 0 ? rest[parents_[j]] : Eigen::Vector3d::Zero()) + joints_[j].offset;
    lo = lo.cwiseMin(rest[j]);
    hi = hi.cwiseMax(rest[j]);
    if (joints_[j].endSite) {
      const Eigen::Vector3d e = rest[j] + *joints_[j].endSite;
      lo = lo.cwiseMin(e);
      hi = hi.cwiseMax(e);
    }
  }
  return (hi - lo).maxCoeff();
}

LengthUnit guessLengthUnit(double restHeight) {
  struct Candidate {
    double metres;
    const char* name;
  };
  static constexpr Candidate kCandidates[] = {
      {1.0, "metres"},
      {0.01, "centimetres"},
      {0.001, "millimetres"},
      {0.0254, "inches"},
      {0.0254 / 0.45, "CMU units (inches / 0.45)"},
  };
  LengthUnit best{1.0, false, "metres (guessed)"};
  if (!(restHeight > 0) || !std::isfinite(restHeight)) return best;
  // A metric unit in which the figure is a person, from a small child to a tall adult (0.75 to
  // 2.5 m; the metric units are 10x apart, so at most one fits), wins: trajex writes BVH in
  // metres and centimetres (--units), 2-year-olds 0.77 m across among them, and nearness to
  // 1.7 m alone would read a figure under 1.07 m in centimetres as inches. (An inch file of a
  // figure over 1.9 m, 75 units, reads as centimetres.)
  for (const Candidate& c : kCandidates) {
    const bool metric = c.metres == 1.0 || c.metres == 0.01 || c.metres == 0.001;
    const double metres = restHeight * c.metres;
    if (metric && metres >= 0.75 && metres <= 2.5)
      return {c.metres, false, std::string(c.name) + " (guessed from the rest pose's size)"};
  }
  double bestDistance = std::numeric_limits<double>::infinity();
  for (const Candidate& c : kCandidates) {
    const double distance = std::abs(std::log(restHeight * c.metres / 1.7));
    if (distance < bestDistance) {
      bestDistance = distance;
      best = {c.metres, false, std::string(c.name) + " (guessed from the rest pose's size)"};
    }
  }
  return best;
}

}  // namespace trajex::core
