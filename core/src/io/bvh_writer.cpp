#include <cmath>
#include <stdexcept>
#include <vector>

#include "number_format.h"
#include "trajex/core/bvh_layout.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/bvh.h"

namespace trajex::core::io {

using detail::appendNumber;

namespace {

void appendVector(std::string& out, const Eigen::Vector3d& v, const BvhWriteOptions& options) {
  const Eigen::Vector3d scaled = v * options.lengthScale;
  appendNumber(out, scaled.x(), options.precision);
  out += ' ';
  appendNumber(out, scaled.y(), options.precision);
  out += ' ';
  appendNumber(out, scaled.z(), options.precision);
}

// The hierarchy below root r, depth first with children in joint order. A stack of its own
// instead of recursion: the close brace of a joint is pushed before its children.
void writeHierarchy(std::string& out, const Skeleton& s,
                    const std::vector<std::vector<int>>& children, int r,
                    const BvhWriteOptions& options) {
  struct Item {
    int joint;
    int depth;
    bool close;
  };
  std::vector<Item> stack{{r, 0, false}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const std::string indent(item.depth, '\t');
    const Joint& joint = s.joint(item.joint);
    if (item.close) {
      if (joint.endSite) {
        out += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET ";
        appendVector(out, *joint.endSite, options);
        out += '\n' + indent + "\t}\n";
      }
      out += indent + "}\n";
      continue;
    }
    out += indent;
    out += joint.parent < 0 ? "ROOT " : "JOINT ";
    out += joint.name;
    out += '\n' + indent + "{\n" + indent + "\tOFFSET ";
    appendVector(out, joint.offset, options);
    out += '\n' + indent + "\tCHANNELS " + std::to_string(joint.channels.size());
    for (Channel c : joint.channels) {
      out += ' ';
      out += channelName(c);
    }
    out += '\n';
    stack.push_back({item.joint, item.depth, true});
    const std::vector<int>& below = children[item.joint];
    for (auto c = below.rbegin(); c != below.rend(); ++c)
      stack.push_back({*c, item.depth + 1, false});
  }
}

}  // namespace

std::string formatBvh(const Skeleton& skeleton, const Motion& motion,
                      const BvhWriteOptions& options) {
  if (!skeleton.isBvhCompatible())
    throw std::logic_error("formatBvh needs a BVH-compatible skeleton (use toBvh first)");
  if (motion.channels().cols() != skeleton.channelCount())
    throw std::logic_error("motion and skeleton have different channel counts");
  if (!(options.lengthScale > 0) || !std::isfinite(options.lengthScale))
    throw std::logic_error("the BVH length scale must be a finite number above 0");
  std::vector<std::vector<int>> children(skeleton.jointCount());
  for (int j = 0; j < skeleton.jointCount(); ++j)
    if (skeleton.parent(j) >= 0) children[skeleton.parent(j)].push_back(j);

  std::string out;
  const auto& values = motion.channels();
  out.reserve(4096 + static_cast<std::size_t>(values.size()) * 12);
  out += "HIERARCHY\n";
  for (int r : skeleton.roots()) writeHierarchy(out, skeleton, children, r, options);
  out += "MOTION\nFrames: " + std::to_string(motion.frameCount()) + "\nFrame Time: ";
  appendNumber(out, motion.frameTime(), options.precision);
  out += '\n';
  // Translation channels are lengths (a BVH value replaces that component of the offset).
  std::vector<double> columnScale(static_cast<std::size_t>(values.cols()), 1.0);
  for (int j = 0; j < skeleton.jointCount(); ++j)
    for (std::size_t k = 0; k < skeleton.joint(j).channels.size(); ++k)
      if (isTranslation(skeleton.joint(j).channels[k]))
        columnScale[static_cast<std::size_t>(skeleton.channelOffset(j)) + k] = options.lengthScale;
  for (Eigen::Index f = 0; f < values.rows(); ++f) {
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      if (c) out += ' ';
      appendNumber(out, values(f, c) * columnScale[static_cast<std::size_t>(c)], options.precision);
    }
    out += '\n';
  }
  return out;
}

void writeBvh(const std::string& path, const Skeleton& skeleton, const Motion& motion,
              const BvhWriteOptions& options) {
  writeFileAtomically(path, formatBvh(skeleton, motion, options));
}

Take toBvh(const Take& take) {
  if (take.skeleton.isBvhCompatible()) return take;
  SkeletalMotion bvh = toBvhLayout(take.skeleton, take.motion);
  Take out = take;
  out.skeleton = std::move(bvh.skeleton);
  out.motion = std::move(bvh.motion);
  out.format = Format::Bvh;
  return out;
}

}  // namespace trajex::core::io
