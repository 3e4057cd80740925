#include "trajex/core/motion_join.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "trajex/core/easing.h"

namespace trajex::core {

double headingAboutY(const Eigen::Quaterniond& rotation) {
  // The twist about Y keeps the quaternion's w and y parts; its angle is 2·atan2(y, w). A
  // rotation that turns the vertical upside down has no twist (w = y = 0): heading 0.
  const Eigen::Quaterniond q = rotation.normalized();
  if (std::abs(q.w()) + std::abs(q.y()) < 1e-12) return 0.0;
  return 2.0 * std::atan2(q.y(), q.w());
}

Eigen::Quaterniond rotationAboutY(double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
}

JoinedMotion joinMotions(const Skeleton& skeleton, std::span<const Motion> pieces,
                         std::span<const int> fadeFrames) {
  if (!skeleton.isBvhCompatible() || skeleton.roots().size() != 1)
    throw std::invalid_argument("joinMotions needs a BVH-compatible skeleton with one root");
  if (pieces.empty() || fadeFrames.size() + 1 != pieces.size())
    throw std::invalid_argument("joinMotions needs one fade between every two pieces");
  const int joints = skeleton.jointCount();
  const int root = skeleton.roots().front();
  const std::size_t count = pieces.size();
  for (std::size_t k = 0; k < count; ++k) {
    if (pieces[k].jointCount() != joints)
      throw std::invalid_argument("joinMotions: piece " + std::to_string(k) +
                                  " is of another skeleton");
    const int in = k > 0 ? fadeFrames[k - 1] : 0;
    const int out = k + 1 < count ? fadeFrames[k] : 0;
    if ((k > 0 && in < 1) || (k + 1 < count && out < 1) || pieces[k].frameCount() < in + out ||
        pieces[k].frameCount() < 1)
      throw std::invalid_argument("joinMotions: piece " + std::to_string(k) +
                                  " is shorter than its fades");
  }

  JoinedMotion out;
  out.alignments.resize(count);
  out.pieceFirst.resize(count);
  int frames = pieces[0].frameCount();
  for (std::size_t k = 1; k < count; ++k) {
    const Motion& prev = pieces[k - 1];
    const Motion& next = pieces[k];
    const int n = fadeFrames[k - 1];
    const int first = out.pieceFirst[k - 1] + prev.frameCount() - n;
    const int mid = (n - 1) / 2;
    out.pieceFirst[k] = first;
    out.joinFrames.push_back(first + mid);
    // Both pieces are aligned at the cut, the middle of the fade, where each weighs one half:
    // there the next piece faces where the previous one faces and stands where it stands.
    // Aligning the next piece's first frame to the previous piece's last one instead would
    // put the two a fade's length of travel apart within the fade, and blending across that
    // gap would make the root rush ahead (up to 2.5× its speed with a smoothstep weight).
    const JoinAlignment& a = out.alignments[k - 1];
    const Eigen::Quaterniond qa = rotationAboutY(a.yaw);
    const int prevFrame = prev.frameCount() - n + mid;
    const double prevHeading = headingAboutY(qa * prev.localRotation(root, prevFrame));
    const double nextHeading = headingAboutY(next.localRotation(root, mid));
    JoinAlignment& b = out.alignments[k];
    b.yaw = std::remainder(prevHeading - nextHeading, 2.0 * M_PI);
    const Eigen::Vector3d prevAt = qa * prev.localTranslation(root, prevFrame) + a.translation;
    const Eigen::Vector3d nextAt = rotationAboutY(b.yaw) * next.localTranslation(root, mid);
    // Horizontal only: each piece keeps the height it was captured at (the vertical is not
    // where the ground is, and floors differ between sessions only by small offsets).
    b.translation = prevAt - nextAt;
    b.translation.y() = 0;
    frames += next.frameCount() - n;
  }

  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(joints) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  auto at = [frames](int j, int f) { return static_cast<std::size_t>(j) * frames + f; };
  // Each piece's frames with its alignment; the root alone carries the rigid motion, so every
  // joint keeps its place relative to the root up to the turn about Y.
  auto pose = [&](std::size_t k, int j, int f, Eigen::Quaterniond& q, Eigen::Vector3d& t) {
    q = pieces[k].localRotation(j, f);
    t = pieces[k].localTranslation(j, f);
    if (j == root) {
      const Eigen::Quaterniond turn = rotationAboutY(out.alignments[k].yaw);
      q = turn * q;
      t = turn * t + out.alignments[k].translation;
    }
  };
  for (std::size_t k = 0; k < count; ++k) {
    const int n = k > 0 ? fadeFrames[k - 1] : 0;
    for (int j = 0; j < joints; ++j)
      for (int f = 0; f < pieces[k].frameCount(); ++f) {
        Eigen::Quaterniond q;
        Eigen::Vector3d t;
        pose(k, j, f, q, t);
        const std::size_t i = at(j, out.pieceFirst[k] + f);
        if (f < n) {
          // The fade: the previous piece's frame is already here. Its weight eases out with a
          // smoothstep, so the blend starts and ends with the pieces' own velocities; weights
          // (f + 1)/(n + 1) keep both ends off 0 and 1 and put one half at the middle frame.
          // Rotations are slerped (shortest arc), translations lerped.
          const double w = smoothstep(static_cast<double>(f + 1) / (n + 1));
          rotations[i] = rotations[i].slerp(w, q).normalized();
          translations[i] = (1 - w) * translations[i] + w * t;
        } else {
          rotations[i] = q;
          translations[i] = t;
        }
      }
  }
  out.motion = Motion::fromPose(skeleton, pieces[0].frameTime(), rotations, translations);
  return out;
}

}  // namespace trajex::core
