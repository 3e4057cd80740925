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
    if ((k > 0 && in < 1) || (k + 1 < count && out < 1) || pieces[k].frameCount() <= in + out)
      throw std::invalid_argument("joinMotions: piece " + std::to_string(k) +
                                  " is shorter than its fades");
  }

  JoinedMotion out;
  out.alignments.resize(count);
  out.pieceFirst.resize(count);
  int frames = pieces[0].frameCount();
  for (std::size_t k = 1; k < count; ++k) {
    out.pieceFirst[k] = out.pieceFirst[k - 1] + pieces[k - 1].frameCount() - fadeFrames[k - 1];
    out.joinFrames.push_back(out.pieceFirst[k] + (fadeFrames[k - 1] - 1) / 2);
    frames += pieces[k].frameCount() - fadeFrames[k - 1];
  }

  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(joints) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  auto at = [frames](int j, int f) { return static_cast<std::size_t>(j) * frames + f; };
  // A piece's root with its alignment; the root alone carries the rigid motion, so every joint
  // keeps its place relative to the root up to the turn about Y.
  auto rootRotation = [&](std::size_t k, int f) {
    return rotationAboutY(out.alignments[k].yaw) * pieces[k].localRotation(root, f);
  };
  auto rootPosition = [&](std::size_t k, int f) -> Eigen::Vector3d {
    return rotationAboutY(out.alignments[k].yaw) * pieces[k].localTranslation(root, f) +
           out.alignments[k].translation;
  };
  auto write = [&](std::size_t k, int from, int to) {
    for (int j = 0; j < joints; ++j)
      for (int f = from; f < to; ++f) {
        const std::size_t i = at(j, out.pieceFirst[k] + f);
        rotations[i] = j == root ? rootRotation(k, f) : pieces[k].localRotation(j, f);
        translations[i] = j == root ? rootPosition(k, f) : pieces[k].localTranslation(j, f);
      }
  };

  for (std::size_t k = 0; k < count; ++k) {
    const int n = k > 0 ? fadeFrames[k - 1] : 0;
    const int first = out.pieceFirst[k];
    if (k > 0) {
      const std::size_t p = k - 1;
      const int prevFrames = pieces[p].frameCount();
      const int mid = (n - 1) / 2;
      // Turned at the cut, the fade's middle frame where each piece weighs one half: there the
      // next piece faces where the previous one faces, so both move the same way through the
      // fade.
      JoinAlignment& a = out.alignments[k];
      a.yaw = std::remainder(headingAboutY(rootRotation(p, prevFrames - n + mid)) -
                                 headingAboutY(pieces[k].localRotation(root, mid)),
                             2.0 * M_PI);
      // The root's horizontal path through the fade is the blend of the two pieces' steps, not
      // of their positions: blending positions of two tracks that move apart adds the rate the
      // weight changes times their distance, and the root would rush ahead; a blend of two
      // steps is never longer than the longer one, so the speed stays within the pieces'. The
      // next piece is then placed where that path ends, so it starts where the previous one
      // went. Heights are blended as positions: each piece keeps the height it was captured
      // at.
      const Eigen::Quaterniond turn = rotationAboutY(a.yaw);
      Eigen::Vector3d path = translations[at(root, first - 1)];
      std::vector<Eigen::Vector3d> fade(static_cast<std::size_t>(n));
      for (int f = 0; f < n; ++f) {
        const double w = smoothstep(static_cast<double>(f + 1) / (n + 1));
        const int pf = prevFrames - n + f;
        const Eigen::Vector3d prevStep = rootPosition(p, pf) - rootPosition(p, pf - 1);
        // The next piece's first step is taken as its step into frame 1.
        const int nf = std::max(f, 1);
        const Eigen::Vector3d nextStep = turn * (pieces[k].localTranslation(root, nf) -
                                                 pieces[k].localTranslation(root, nf - 1));
        path += (1 - w) * prevStep + w * nextStep;
        fade[static_cast<std::size_t>(f)] = path;
        fade[static_cast<std::size_t>(f)].y() =
            (1 - w) * rootPosition(p, pf).y() + w * pieces[k].localTranslation(root, f).y();
      }
      a.translation = fade.back() - turn * pieces[k].localTranslation(root, n - 1);
      a.translation.y() = 0;
      // Rotations are slerped (shortest arc) and the other joints' translations lerped, with
      // the same weight: a smoothstep, so the blend starts and ends with the pieces' own
      // velocities; weights (f + 1)/(n + 1) keep both ends off 0 and 1 and put one half at
      // the middle frame when n is odd.
      for (int j = 0; j < joints; ++j)
        for (int f = 0; f < n; ++f) {
          const double w = smoothstep(static_cast<double>(f + 1) / (n + 1));
          const std::size_t i = at(j, first + f);
          const Eigen::Quaterniond q =
              j == root ? rootRotation(k, f) : pieces[k].localRotation(j, f);
          rotations[i] = rotations[i].slerp(w, q).normalized();
          translations[i] =
              j == root ? fade[static_cast<std::size_t>(f)]
                        : ((1 - w) * translations[i] + w * pieces[k].localTranslation(j, f)).eval();
        }
    }
    write(k, n, pieces[k].frameCount());
  }
  out.motion = Motion::fromPose(skeleton, pieces[0].frameTime(), rotations, translations);
  return out;
}

}  // namespace trajex::core
