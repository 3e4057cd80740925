#pragma once

// World-space joint trajectories. Storage is one column-major frames × (3 · joints) matrix:
// column 3k + c is coordinate c (x, y, z) of joint k over the whole take, so a filter walks one
// channel as a contiguous array and one joint's trajectory is a contiguous frames × 3 block.

#include <Eigen/Core>

namespace trajex::core {

class Trajectories {
 public:
  Trajectories() = default;
  Trajectories(int joints, int frames)
      : joints_(joints), frames_(frames), data_(frames, 3 * joints) {
    data_.setZero();
  }

  // For code that writes every value anyway: skips zeroing the storage.
  static Trajectories uninitialized(int joints, int frames) {
    Trajectories t;
    t.joints_ = joints;
    t.frames_ = frames;
    t.data_.resize(frames, 3 * joints);
    return t;
  }

  int jointCount() const { return joints_; }
  int frameCount() const { return frames_; }

  Eigen::Vector3d position(int joint, int frame) const {
    return {data_(frame, 3 * joint), data_(frame, 3 * joint + 1), data_(frame, 3 * joint + 2)};
  }
  void setPosition(int joint, int frame, const Eigen::Vector3d& p) {
    data_(frame, 3 * joint) = p.x();
    data_(frame, 3 * joint + 1) = p.y();
    data_(frame, 3 * joint + 2) = p.z();
  }

  auto joint(int j) { return data_.middleCols(3 * j, 3); }  // frames × 3
  auto joint(int j) const { return data_.middleCols(3 * j, 3); }
  auto channel(int j, int axis) { return data_.col(3 * j + axis); }  // frames
  auto channel(int j, int axis) const { return data_.col(3 * j + axis); }

  Eigen::MatrixXd& data() { return data_; }
  const Eigen::MatrixXd& data() const { return data_; }

 private:
  int joints_ = 0;
  int frames_ = 0;
  Eigen::MatrixXd data_;
};

}  // namespace trajex::core
