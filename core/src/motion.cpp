#include "trajex/core/motion.h"

#include <array>
#include <cmath>
#include <stdexcept>

#include "trajex/core/error.h"
#include "trajex/core/limits.h"

namespace trajex::core {

namespace {

// q ⊗ (cos h, sin h · e_axis) without building the second quaternion: decoding every
// joint-frame of a take is the hot loop of reading a file.
inline void multiplyByAxisRotation(Eigen::Quaterniond& q, int axis, double halfAngle) {
  const double c = std::cos(halfAngle);
  const double s = std::sin(halfAngle);
  double v[3] = {q.x(), q.y(), q.z()};
  const double w = q.w();
  const int a1 = (axis + 1) % 3;
  const int a2 = (axis + 2) % 3;
  // (w, v) ⊗ (c, s·e) = (w·c − s·v_axis, c·v + s·w·e + s·(v × e)); (v × e_axis) has v[a2] at a1
  // and −v[a1] at a2.
  const double nw = w * c - s * v[axis];
  double nv[3];
  nv[axis] = c * v[axis] + s * w;
  nv[a1] = c * v[a1] + s * v[a2];
  nv[a2] = c * v[a2] - s * v[a1];
  q = Eigen::Quaterniond(nw, nv[0], nv[1], nv[2]);
}

}  // namespace

Motion Motion::fromChannels(const Skeleton& skeleton, double frameTime, ChannelMatrix values,
                            Decoding decoding) {
  if (!(frameTime >= kMinFrameTime && frameTime <= kMaxFrameTime))
    throw InputError("expected a frame time from 1e-06 s (1 MHz) to 3600 s");
  if (values.cols() != skeleton.channelCount())
    throw InputError("motion has " + std::to_string(values.cols()) + " channels, the skeleton " +
                     std::to_string(skeleton.channelCount()));
  Motion m;
  m.frames_ = static_cast<int>(values.rows());
  m.joints_ = skeleton.jointCount();
  m.frameTime_ = frameTime;
  m.channels_ = std::move(values);
  m.decoded_ = false;
  if (decoding == Decoding::Full) m.decode(skeleton);
  return m;
}

void Motion::decode(const Skeleton& skeleton) {
  decoded_ = true;
  const int n = joints_;
  const std::size_t frames = static_cast<std::size_t>(frames_);
  rotations_.resize(n * frames);
  translationSlot_.assign(n, -1);
  restOffsets_.resize(n);
  int slots = 0;
  for (int j = 0; j < n; ++j) {
    restOffsets_[j] = skeleton.joint(j).offset;
    if (skeleton.hasAnimatedTranslation(j)) translationSlot_[j] = slots++;
  }
  translations_.resize(static_cast<std::size_t>(slots) * frames);

  // Rotations: frame by frame, so the row-major channel matrix is read in order.
  struct RotationPlan {
    int joint;
    std::array<int, 3> column;  // channel column of each matrix-order axis, or -1
    std::array<Axis, 3> axes;
    bool hasAxis;
    Eigen::Quaterniond axis;
  };
  std::vector<RotationPlan> plans;
  for (int j = 0; j < n; ++j) {
    if (skeleton.rotationChannelCount(j) == 0) {
      std::fill_n(rotations_.begin() + static_cast<std::ptrdiff_t>(j * frames), frames,
                  Eigen::Quaterniond::Identity());
      continue;
    }
    const Joint& joint = skeleton.joint(j);
    RotationPlan plan{j,
                      {-1, -1, -1},
                      skeleton.rotationOrder(j).axes,
                      !joint.axis.isApprox(Eigen::Quaterniond::Identity(), 1e-15),
                      joint.axis};
    for (int m = 0; m < 3; ++m) {
      const int c = skeleton.rotationChannels(j)[m];
      if (c >= 0) plan.column[m] = skeleton.channelOffset(j) + c;
    }
    plans.push_back(plan);
  }
  const bool degrees = skeleton.angleUnit() == AngleUnit::Degrees;
  for (std::size_t f = 0; f < frames; ++f) {
    const double* row = channels_.row(static_cast<Eigen::Index>(f)).data();
    for (const RotationPlan& plan : plans) {
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      for (int m = 0; m < 3; ++m)
        if (plan.column[m] >= 0 && row[plan.column[m]] != 0) {  // zero channels are common
          const double v = row[plan.column[m]];
          multiplyByAxisRotation(q, static_cast<int>(plan.axes[m]),
                                 0.5 * (degrees ? degToRad(v) : v));
        }
      rotations_[plan.joint * frames + f] =
          plan.hasAxis ? plan.axis * q * plan.axis.conjugate() : q;
    }
  }

  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joint(j);
    const int base = skeleton.channelOffset(j);
    const int slot = translationSlot_[j];
    if (slot < 0) continue;
    Eigen::Vector3d* out = translations_.data() + slot * frames;
    // The parent's `l` dof (ASF) moves this joint along the parent bone.
    int parentLength = -1;
    Eigen::Vector3d parentDirection = Eigen::Vector3d::Zero();
    if (joint.parent >= 0) {
      const Joint& p = skeleton.joint(joint.parent);
      for (int c = 0; c < static_cast<int>(p.channels.size()); ++c)
        if (p.channels[c] == Channel::Length) {
          parentLength = skeleton.channelOffset(joint.parent) + c;
          parentDirection = p.lengthDirection.normalized();
        }
    }
    for (std::size_t f = 0; f < frames; ++f) {
      Eigen::Vector3d t = joint.offset;
      Eigen::Vector3d added = Eigen::Vector3d::Zero();
      for (int c = 0; c < static_cast<int>(joint.channels.size()); ++c) {
        const Channel ch = joint.channels[c];
        if (!isTranslation(ch)) continue;
        const double v = channels_(f, base + c);
        if (joint.convention == ChannelConvention::Bvh)
          t[channelAxis(ch)] = v;
        else
          added[channelAxis(ch)] = v;
      }
      if (joint.convention == ChannelConvention::Asf) t += joint.axis * added;
      if (parentLength >= 0) t += channels_(f, parentLength) * parentDirection;
      out[f] = t;
    }
  }
}

Motion Motion::fromPose(const Skeleton& skeleton, double frameTime,
                        std::span<const Eigen::Quaterniond> rotations,
                        std::span<const Eigen::Vector3d> translations) {
  if (!skeleton.isBvhCompatible())
    throw std::logic_error("fromPose needs a BVH-compatible skeleton");
  const int n = skeleton.jointCount();
  if (rotations.size() % n != 0 || translations.size() != rotations.size())
    throw std::logic_error("fromPose: rotations and translations must be joints × frames");
  const int frames = static_cast<int>(rotations.size() / n);
  ChannelMatrix values(frames, skeleton.channelCount());
  const bool degrees = skeleton.angleUnit() == AngleUnit::Degrees;
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joint(j);
    const int base = skeleton.channelOffset(j);
    const EulerOrder& order = skeleton.rotationOrder(j);
    const auto& rc = skeleton.rotationChannels(j);
    const bool rotated = skeleton.rotationChannelCount(j) == 3;
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    for (int f = 0; f < frames; ++f) {
      const std::size_t i = static_cast<std::size_t>(j) * frames + f;
      if (rotated) {
        previous = quaternionToEuler(rotations[i], order, previous);
        for (int m = 0; m < 3; ++m)
          values(f, base + rc[m]) = degrees ? radToDeg(previous[m]) : previous[m];
      }
      for (int c = 0; c < static_cast<int>(joint.channels.size()); ++c)
        if (isTranslation(joint.channels[c]))
          values(f, base + c) = translations[i][channelAxis(joint.channels[c])];
    }
  }
  return fromChannels(skeleton, frameTime, std::move(values));
}

std::size_t Motion::memoryBytes() const {
  return sizeof(*this) + channels_.size() * sizeof(double) +
         rotations_.capacity() * sizeof(Eigen::Quaterniond) +
         translations_.capacity() * sizeof(Eigen::Vector3d) +
         translationSlot_.capacity() * sizeof(int) +
         restOffsets_.capacity() * sizeof(Eigen::Vector3d);
}

Motion Motion::slice(int first, int count) const {
  if (first < 0 || count < 0 || first + count > frames_)
    throw std::out_of_range("frame range outside the motion");
  Motion m;
  m.frames_ = count;
  m.joints_ = joints_;
  m.frameTime_ = frameTime_;
  m.decoded_ = decoded_;
  m.channels_ = channels_.middleRows(first, count);
  m.translationSlot_ = translationSlot_;
  m.restOffsets_ = restOffsets_;
  m.rotations_.resize(static_cast<std::size_t>(joints_) * count);
  for (int j = 0; j < joints_; ++j)
    for (int f = 0; f < count; ++f)
      m.rotations_[static_cast<std::size_t>(j) * count + f] = localRotation(j, first + f);
  int slots = 0;
  for (int s : translationSlot_) slots = std::max(slots, s + 1);
  m.translations_.resize(static_cast<std::size_t>(slots) * count);
  for (int s = 0; s < slots; ++s)
    for (int f = 0; f < count; ++f)
      m.translations_[static_cast<std::size_t>(s) * count + f] =
          translations_[static_cast<std::size_t>(s) * frames_ + first + f];
  return m;
}

}  // namespace trajex::core
