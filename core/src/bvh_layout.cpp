#include "trajex/core/bvh_layout.h"

#include <vector>

namespace trajex::core {

SkeletalMotion toBvhLayout(const Skeleton& s, const Motion& motion) {
  if (s.isBvhCompatible()) return {s, motion};
  std::vector<Joint> joints;
  joints.reserve(s.jointCount());
  for (int j = 0; j < s.jointCount(); ++j) {
    const Joint& from = s.joint(j);
    Joint to;
    to.name = from.name;
    to.parent = from.parent;
    to.offset = from.offset;
    to.endSite = from.endSite;
    if (from.parent < 0 || s.hasAnimatedTranslation(j))
      to.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
    to.channels.insert(to.channels.end(),
                       {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation});
    joints.push_back(std::move(to));
  }
  Skeleton skeleton(std::move(joints), s.lengthUnit(), AngleUnit::Degrees);
  const int frames = motion.frameCount();
  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(s.jointCount()) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  for (int j = 0; j < s.jointCount(); ++j)
    for (int f = 0; f < frames; ++f) {
      rotations[static_cast<std::size_t>(j) * frames + f] = motion.localRotation(j, f);
      translations[static_cast<std::size_t>(j) * frames + f] = motion.localTranslation(j, f);
    }
  Motion out = Motion::fromPose(skeleton, motion.frameTime(), rotations, translations);
  return {std::move(skeleton), std::move(out)};
}

}  // namespace trajex::core
