#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "text.h"
#include "trajex/core/error.h"
#include "trajex/core/io/asf_amc.h"
#include "trajex/core/joint_names.h"

namespace trajex::core::io {

using detail::quote;

namespace {

struct Line {
  long number = 0;
  std::vector<std::string_view> tokens;
};

// Splits ASF text into non-empty, non-comment lines of tokens.
std::vector<Line> tokenize(std::string_view text) {
  std::vector<Line> lines;
  long number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    ++number;
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    Line l{number, {}};
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && detail::isSpace(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !detail::isSpace(line[i])) ++i;
      if (i > start) l.tokens.push_back(line.substr(start, i - start));
    }
    if (!l.tokens.empty()) lines.push_back(std::move(l));
    if (eol == text.size()) break;
  }
  return lines;
}

struct Bone {
  std::string name;
  long line = 0;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double length = 0;
  bool haveDirection = false;
  bool haveLength = false;
  Eigen::Vector3d axisAngles = Eigen::Vector3d::Zero();
  std::string axisOrder = "XYZ";
  std::vector<Channel> dofs;
  std::vector<ChannelLimit> limits;
};

class AsfParser {
 public:
  AsfParser(std::string_view text, std::string name)
      : name_(std::move(name)), lines_(tokenize(text)) {}

  Skeleton parse() {
    if (lines_.empty()) fail(0, "the file is empty; expected an ASF skeleton");
    while (i_ < lines_.size()) {
      const Line& l = lines_[i_];
      const std::string keyword = foldCase(l.tokens[0]);
      ++i_;
      if (keyword == ":version" || keyword == ":name") {
        continue;
      } else if (keyword == ":units") {
        parseUnits();
      } else if (keyword == ":documentation") {
        while (i_ < lines_.size() && lines_[i_].tokens[0][0] != ':') ++i_;
      } else if (keyword == ":root") {
        parseRoot(l.number);
      } else if (keyword == ":bonedata") {
        parseBones();
      } else if (keyword == ":hierarchy") {
        parseHierarchy(l.number);
      } else if (keyword[0] == ':') {
        // Unknown sections (e.g. :skin) are skipped with their lines.
        while (i_ < lines_.size() && lines_[i_].tokens[0][0] != ':') ++i_;
      } else {
        fail(l.number,
             "expected a ':' section keyword (:units, :root, :bonedata, :hierarchy), found " +
                 quote(l.tokens[0]));
      }
    }
    if (!haveRoot_) fail(0, "no :root section");
    if (!haveHierarchy_) fail(0, "no :hierarchy section");
    return build();
  }

 private:
  [[noreturn]] void fail(long line, const std::string& message) const {
    throw InputError(name_, line, message);
  }

  double number(const Line& l, std::size_t t, const char* what, bool allowInfinite = false) const {
    if (t >= l.tokens.size()) fail(l.number, std::string("expected ") + what);
    std::string_view tok = l.tokens[t];
    auto v = detail::toDouble(tok);
    if (!v) fail(l.number, std::string("expected ") + what + ", found " + quote(tok));
    if (!allowInfinite && !std::isfinite(*v)) fail(l.number, std::string(what) + " is not finite");
    if (std::isnan(*v)) fail(l.number, std::string(what) + " is not a number");
    if (std::isfinite(*v) && std::abs(*v) > kMaxFileValue)
      fail(l.number, std::string("expected ") + what + " of at most " + kMaxFileValueText +
                         " in magnitude, found " + quote(tok));
    return *v;
  }

  Eigen::Vector3d vector3(const Line& l, const char* what) const {
    if (l.tokens.size() < 4) fail(l.number, std::string("expected 3 numbers after ") + what);
    return {number(l, 1, what), number(l, 2, what), number(l, 3, what)};
  }

  bool atSectionEnd() const { return i_ >= lines_.size() || lines_[i_].tokens[0][0] == ':'; }

  void parseUnits() {
    while (!atSectionEnd()) {
      const Line& l = lines_[i_++];
      const std::string key = foldCase(l.tokens[0]);
      if (l.tokens.size() < 2) fail(l.number, "expected a value after " + quote(l.tokens[0]));
      if (key == "length") {
        lengthMultiplier_ = number(l, 1, "a length multiplier");
        if (!(lengthMultiplier_ > 0)) fail(l.number, "the length multiplier must be positive");
        haveLength_ = true;
      } else if (key == "angle") {
        const std::string v = foldCase(l.tokens[1]);
        if (v == "deg" || v == "degree" || v == "degrees")
          angleUnit_ = AngleUnit::Degrees;
        else if (v == "rad" || v == "radian" || v == "radians")
          angleUnit_ = AngleUnit::Radians;
        else
          fail(l.number, "expected 'angle deg' or 'angle rad', found " + quote(l.tokens[1]));
      } else if (key == "mass") {
        number(l, 1, "a mass multiplier");
      }
    }
  }

  double toRadians(double v) const { return angleUnit_ == AngleUnit::Degrees ? degToRad(v) : v; }

  void parseRoot(long sectionLine) {
    haveRoot_ = true;
    rootLine_ = sectionLine;
    while (!atSectionEnd()) {
      const Line& l = lines_[i_++];
      const std::string key = foldCase(l.tokens[0]);
      if (key == "order") {
        rootOrder_.clear();
        for (std::size_t t = 1; t < l.tokens.size(); ++t) {
          const std::string d = foldCase(l.tokens[t]);
          auto ch = dofChannel(d);
          if (!ch || *ch == Channel::Length)
            fail(l.number, "expected TX, TY, TZ, RX, RY or RZ in the root order, found " +
                               quote(l.tokens[t]));
          if (std::find(rootOrder_.begin(), rootOrder_.end(), *ch) != rootOrder_.end())
            fail(l.number, "the root order lists " + quote(l.tokens[t]) + " twice");
          rootOrder_.push_back(*ch);
        }
      } else if (key == "axis") {
        if (l.tokens.size() != 2)
          fail(l.number, "expected a rotation order such as XYZ after 'axis'");
        rootAxis_ = orderFrom(l, l.tokens[1]);
      } else if (key == "position") {
        rootPosition_ = vector3(l, "position");
      } else if (key == "orientation") {
        rootOrientation_ = vector3(l, "orientation");
      } else {
        fail(l.number,
             "expected order, axis, position or orientation in :root, found " + quote(l.tokens[0]));
      }
    }
  }

  std::string orderFrom(const Line& l, std::string_view token) const {
    std::string upper(token);
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    try {
      (void)EulerOrder::fromString(upper);
    } catch (const InputError&) {
      fail(l.number, "expected a rotation order of X, Y and Z (e.g. XYZ), found " + quote(token));
    }
    return upper;
  }

  static std::optional<Channel> dofChannel(const std::string& d) {
    if (d == "tx") return Channel::Xposition;
    if (d == "ty") return Channel::Yposition;
    if (d == "tz") return Channel::Zposition;
    if (d == "rx") return Channel::Xrotation;
    if (d == "ry") return Channel::Yrotation;
    if (d == "rz") return Channel::Zrotation;
    if (d == "l") return Channel::Length;
    return std::nullopt;
  }

  void parseBones() {
    while (!atSectionEnd()) {
      const Line& l = lines_[i_++];
      if (foldCase(l.tokens[0]) != "begin")
        fail(l.number, "expected 'begin' of a bone in :bonedata, found " + quote(l.tokens[0]));
      // The root is a joint too.
      if (static_cast<int>(bones_.size()) + 1 >= kMaxJoints)
        fail(l.number, "more than " + std::to_string(kMaxJoints) + " joints");
      Bone bone;
      bone.line = l.number;
      bool closed = false;
      while (i_ < lines_.size()) {
        const Line& b = lines_[i_++];
        const std::string key = foldCase(b.tokens[0]);
        if (key == "end") {
          closed = true;
          break;
        }
        if (key[0] == ':' || key == "begin")
          fail(b.number,
               "expected 'end' to close the bone that starts on line " + std::to_string(bone.line));
        if (key == "id" || key == "bodymass" || key == "cofmass") {
          continue;
        } else if (key == "name") {
          if (b.tokens.size() != 2) fail(b.number, "expected one bone name after 'name'");
          bone.name = std::string(b.tokens[1]);
        } else if (key == "direction") {
          bone.direction = vector3(b, "direction");
          bone.haveDirection = true;
        } else if (key == "length") {
          bone.length = number(b, 1, "a bone length");
          if (bone.length < 0) fail(b.number, "a bone length must not be negative");
          bone.haveLength = true;
        } else if (key == "axis") {
          if (b.tokens.size() != 5)
            fail(b.number, "expected 'axis a b c ORDER' (three angles and e.g. XYZ)");
          bone.axisAngles = {number(b, 1, "an axis angle"), number(b, 2, "an axis angle"),
                             number(b, 3, "an axis angle")};
          bone.axisOrder = orderFrom(b, b.tokens[4]);
        } else if (key == "dof") {
          for (std::size_t t = 1; t < b.tokens.size(); ++t) {
            auto ch = dofChannel(foldCase(b.tokens[t]));
            if (!ch)
              fail(b.number,
                   "unknown dof " + quote(b.tokens[t]) + "; expected rx, ry, rz, tx, ty, tz or l");
            if (std::find(bone.dofs.begin(), bone.dofs.end(), *ch) != bone.dofs.end())
              fail(b.number, "dof " + quote(b.tokens[t]) + " is listed twice");
            bone.dofs.push_back(*ch);
          }
        } else if (key == "limits") {
          parseLimits(bone, b);
        } else {
          fail(b.number, "unknown bone field " + quote(b.tokens[0]));
        }
      }
      if (!closed) fail(bone.line, "the bone that starts here has no 'end'");
      if (bone.name.empty()) fail(bone.line, "bone without a name");
      if (!bone.haveDirection) fail(bone.line, "bone " + quote(bone.name) + " has no direction");
      if (!bone.haveLength) fail(bone.line, "bone " + quote(bone.name) + " has no length");
      if (bone.direction.norm() < 1e-12 && bone.length > 0)
        fail(bone.line, "bone " + quote(bone.name) + " has a zero direction");
      if (!bone.limits.empty() && bone.limits.size() != bone.dofs.size())
        fail(bone.line, "bone " + quote(bone.name) + " has " + std::to_string(bone.dofs.size()) +
                            " dofs but " + std::to_string(bone.limits.size()) + " limits");
      if (foldCase(bone.name) == "root" || boneIndex_.count(bone.name))
        fail(bone.line, "bone name " + quote(bone.name) + " is used twice");
      boneIndex_[bone.name] = static_cast<int>(bones_.size());
      bones_.push_back(std::move(bone));
    }
  }

  // "limits (lo hi)" followed by one "(lo hi)" line per further dof.
  void parseLimits(Bone& bone, const Line& first) {
    auto readPairs = [&](const Line& l, std::size_t from) {
      std::string joined;
      for (std::size_t t = from; t < l.tokens.size(); ++t) {
        joined += l.tokens[t];
        joined += ' ';
      }
      for (char& c : joined)
        if (c == '(' || c == ')') c = ' ';
      Line numbers{l.number, {}};
      std::string_view view(joined);
      std::size_t i = 0;
      while (i < view.size()) {
        while (i < view.size() && view[i] == ' ') ++i;
        const std::size_t s = i;
        while (i < view.size() && view[i] != ' ') ++i;
        if (i > s) numbers.tokens.push_back(view.substr(s, i - s));
      }
      if (numbers.tokens.size() != 2) fail(l.number, "expected a limit pair '(lo hi)'");
      ChannelLimit lim{number(numbers, 0, "a lower limit", true),
                       number(numbers, 1, "an upper limit", true)};
      if (lim.lo > lim.hi) fail(l.number, "a lower limit is above its upper limit");
      bone.limits.push_back(lim);
    };
    readPairs(first, 1);
    while (i_ < lines_.size() && lines_[i_].tokens[0].front() == '(') readPairs(lines_[i_++], 0);
  }

  void parseHierarchy(long sectionLine) {
    haveHierarchy_ = true;
    if (atSectionEnd() || foldCase(lines_[i_].tokens[0]) != "begin")
      fail(sectionLine, "expected 'begin' after :hierarchy");
    ++i_;
    bool closed = false;
    while (i_ < lines_.size()) {
      const Line& l = lines_[i_++];
      if (foldCase(l.tokens[0]) == "end") {
        closed = true;
        break;
      }
      if (l.tokens[0][0] == ':') break;
      const std::string parent(l.tokens[0]);
      if (parent != "root" && !boneIndex_.count(parent))
        fail(l.number, "unknown bone " + quote(parent) + " in :hierarchy");
      for (std::size_t t = 1; t < l.tokens.size(); ++t) {
        const std::string child(l.tokens[t]);
        if (!boneIndex_.count(child))
          fail(l.number, "unknown bone " + quote(child) + " in :hierarchy");
        if (parentOf_.count(child)) fail(l.number, "bone " + quote(child) + " has two parents");
        parentOf_[child] = parent;
        children_[parent].push_back(child);
        childLine_[child] = l.number;
      }
    }
    if (!closed) fail(sectionLine, "the :hierarchy has no 'end'");
  }

  static Eigen::Quaterniond axisFrame(const Eigen::Vector3d& anglesRad, const std::string& order) {
    // Applied in `order`, so the matrix order is reversed.
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 3; ++i) {
      const Axis a = static_cast<Axis>(order[i] - 'X');
      q = axisRotation(a, anglesRad[i]) * q;
    }
    return q;
  }

  Skeleton build() {
    std::vector<Joint> joints;
    Joint root;
    root.name = "root";
    root.offset = rootPosition_;
    root.channels = rootOrder_;
    root.convention = ChannelConvention::Asf;
    root.axis =
        axisFrame(rootOrientation_.unaryExpr([&](double v) { return toRadians(v); }), rootAxis_);
    // `axis XYZ` is the order the root rotations are applied in; matrix order is the reverse.
    EulerOrder order = EulerOrder::fromString(rootAxis_);
    std::reverse(order.axes.begin(), order.axes.end());
    root.rotationOrder = order;
    joints.push_back(root);

    // Depth-first from the root, children in :hierarchy order.
    std::vector<std::pair<std::string, int>> stack;  // bone name, parent joint index
    auto pushChildren = [&](const std::string& parent, int parentJoint) {
      auto it = children_.find(parent);
      if (it == children_.end()) return;
      for (auto c = it->second.rbegin(); c != it->second.rend(); ++c)
        stack.emplace_back(*c, parentJoint);
    };
    pushChildren("root", 0);
    std::vector<char> visited(bones_.size(), 0);
    std::vector<int> depth{0};  // per joint, the root's 0
    while (!stack.empty()) {
      auto [name, parentJoint] = stack.back();
      stack.pop_back();
      const int b = boneIndex_.at(name);
      if (visited[b]) fail(childLine_[name], "the :hierarchy has a cycle through " + quote(name));
      visited[b] = 1;
      depth.push_back(depth[parentJoint] + 1);
      if (depth.back() >= kMaxDepth)
        fail(childLine_[name], "bones are nested more than " + std::to_string(kMaxDepth) +
                                   " deep (at " + quote(name) + ")");
      const Bone& bone = bones_[b];
      Joint j;
      j.name = bone.name;
      j.parent = parentJoint;
      j.convention = ChannelConvention::Asf;
      j.channels = bone.dofs;
      j.limits = bone.limits;  // raw units, like the channel values they bound
      j.axis = axisFrame(bone.axisAngles.unaryExpr([&](double v) { return toRadians(v); }),
                         bone.axisOrder);
      const Eigen::Vector3d dir = bone.direction.norm() > 0
                                      ? Eigen::Vector3d(bone.direction.normalized())
                                      : Eigen::Vector3d::Zero();
      j.lengthDirection = dir;
      // The joint sits at the start of its bone, which is the end of the parent bone.
      j.offset = parentJoint == 0 ? Eigen::Vector3d::Zero()
                                  : endOf(bones_[boneIndex_.at(joints[parentJoint].name)]);
      if (!children_.count(bone.name)) j.endSite = endOf(bone);
      joints.push_back(std::move(j));
      pushChildren(bone.name, static_cast<int>(joints.size()) - 1);
    }
    for (std::size_t b = 0; b < bones_.size(); ++b)
      if (!visited[b])
        fail(bones_[b].line,
             "bone " + quote(bones_[b].name) + " is not reached from the root in :hierarchy");

    LengthUnit unit;
    if (haveLength_) {
      unit = {
          0.0254 / lengthMultiplier_, true,
          "inches x " + std::to_string(lengthMultiplier_).substr(0, 6) + " (ASF :units length)"};
    }
    try {
      if (!haveLength_) {
        Skeleton probe(joints, LengthUnit{}, angleUnit_);
        unit = guessLengthUnit(probe.restHeight());
      }
      return Skeleton(std::move(joints), unit, angleUnit_);
    } catch (const InputError& e) {
      fail(0, e.what());
    }
  }

  static Eigen::Vector3d endOf(const Bone& b) {
    return b.direction.norm() > 0 ? Eigen::Vector3d(b.direction.normalized() * b.length)
                                  : Eigen::Vector3d::Zero();
  }

  std::string name_;
  std::vector<Line> lines_;
  std::size_t i_ = 0;
  double lengthMultiplier_ = 1.0;
  bool haveLength_ = false;
  AngleUnit angleUnit_ = AngleUnit::Degrees;
  bool haveRoot_ = false;
  bool haveHierarchy_ = false;
  long rootLine_ = 0;
  std::vector<Channel> rootOrder_{Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                  Channel::Xrotation, Channel::Yrotation, Channel::Zrotation};
  std::string rootAxis_ = "XYZ";
  Eigen::Vector3d rootPosition_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rootOrientation_ = Eigen::Vector3d::Zero();
  std::vector<Bone> bones_;
  std::unordered_map<std::string, int> boneIndex_;
  std::unordered_map<std::string, std::string> parentOf_;
  std::map<std::string, std::vector<std::string>> children_;
  std::unordered_map<std::string, long> childLine_;
};

}  // namespace

bool looksLikeAsf(std::string_view head) {
  return head.find(":bonedata") != std::string_view::npos ||
         head.find(":root") != std::string_view::npos ||
         head.find(":units") != std::string_view::npos;
}

Skeleton parseAsf(std::string_view text, const std::string& name) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw InputError(name, detail::lineOf(text, nul),
                     "binary data (a NUL byte) in an ASF text file");
  return AsfParser(text, name).parse();
}

Skeleton readAsf(const std::string& path) {
  return parseAsf(detail::readWholeFile(path), path);
}

}  // namespace trajex::core::io
