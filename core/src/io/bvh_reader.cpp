#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unordered_set>

#include "text.h"
#include "trajex/core/error.h"
#include "trajex/core/io/bvh.h"
#include "trajex/core/limits.h"

namespace trajex::core::io {

using detail::Lexer;
using detail::quote;

namespace {

std::optional<Channel> parseChannelName(std::string_view s) {
  static constexpr std::pair<std::string_view, Channel> kNames[] = {
      {"xposition", Channel::Xposition}, {"yposition", Channel::Yposition},
      {"zposition", Channel::Zposition}, {"xrotation", Channel::Xrotation},
      {"yrotation", Channel::Yrotation}, {"zrotation", Channel::Zrotation},
  };
  if (s.size() != 9) return std::nullopt;
  char lower[9];
  for (int i = 0; i < 9; ++i)
    lower[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[i])));
  for (auto& [name, ch] : kNames)
    if (std::string_view(lower, 9) == name) return ch;
  return std::nullopt;
}

class HierarchyParser {
 public:
  HierarchyParser(Lexer& lex) : lex_(lex) {}

  std::vector<Joint> parse() {
    auto t = lex_.next();
    if (t.text != "HIERARCHY")
      lex_.fail(t.line, "expected HIERARCHY at the start of a BVH file, found " +
                            (t.end() ? std::string("the end of the file") : quote(t.text)));
    while (true) {
      t = lex_.next();
      if (t.text == "ROOT") {
        parseJoint(t.line);
      } else if (t.text == "MOTION") {
        if (joints_.empty()) lex_.fail(t.line, "expected a ROOT joint before MOTION");
        return std::move(joints_);
      } else {
        lex_.fail(t.line,
                  std::string(joints_.empty() ? "expected ROOT" : "expected ROOT or MOTION") +
                      ", found " + (t.end() ? std::string("the end of the file") : quote(t.text)));
      }
    }
  }

 private:
  std::string jointName(long keywordLine) {
    auto t = lex_.next();
    if (t.end() || t.text == "{" || t.text == "}") lex_.fail(keywordLine, "expected a joint name");
    std::string name(t.text);
    if (!names_.insert(name).second)
      lex_.fail(t.line, "joint name " + quote(name) + " is used twice");
    return name;
  }

  void expect(std::string_view what, std::string_view context) {
    auto t = lex_.next();
    if (t.text != what)
      lex_.fail(t.line, "expected '" + std::string(what) + "' " + std::string(context) +
                            ", found " +
                            (t.end() ? std::string("the end of the file") : quote(t.text)));
  }

  Eigen::Vector3d offset(const Lexer::Token& keyword) {
    Eigen::Vector3d v;
    lex_.numbersOnLine(keyword, v.data(), 3);
    return v;
  }

  // One ROOT and everything below it. Open joints are kept on a stack of their own rather than
  // the call stack, so no nesting can overflow it.
  void parseJoint(long keywordLine) {
    struct Open {
      int index;
      int depth;
      bool haveOffset = false;
      bool haveChannels = false;
      bool haveChild = false;
    };
    std::vector<Open> open;
    auto begin = [&](int parent, int depth, long line) {
      if (depth >= kMaxDepth)
        lex_.fail(line, "joints are nested more than " + std::to_string(kMaxDepth) + " deep");
      if (static_cast<int>(joints_.size()) >= kMaxJoints)
        lex_.fail(line, "more than " + std::to_string(kMaxJoints) + " joints");
      Joint joint;
      joint.name = jointName(line);
      joint.parent = parent;
      expect("{", "after the name of joint " + quote(joint.name));
      joints_.push_back(std::move(joint));
      open.push_back({static_cast<int>(joints_.size()) - 1, depth});
    };
    begin(-1, 0, keywordLine);
    while (!open.empty()) {
      const int index = open.back().index;
      Joint& joint = joints_[index];
      auto t = lex_.next();
      if (t.text == "OFFSET") {
        if (open.back().haveOffset)
          lex_.fail(t.line, "joint " + quote(joint.name) + " has two OFFSETs");
        joint.offset = offset(t);
        open.back().haveOffset = true;
      } else if (t.text == "CHANNELS") {
        if (open.back().haveChannels)
          lex_.fail(t.line, "joint " + quote(joint.name) + " has two CHANNELS lines");
        parseChannels(joint, t.line);
        open.back().haveChannels = true;
      } else if (t.text == "JOINT") {
        open.back().haveChild = true;
        begin(index, open.back().depth + 1, t.line);
      } else if (t.text == "End") {
        auto site = lex_.next();
        if (site.text != "Site") lex_.fail(site.line, "expected 'Site' after 'End'");
        if (joint.endSite) lex_.fail(t.line, "joint " + quote(joint.name) + " has two End Sites");
        expect("{", "after End Site");
        const auto keyword = lex_.next();
        if (keyword.text != "OFFSET")
          lex_.fail(keyword.line,
                    "expected 'OFFSET' in End Site, found " +
                        (keyword.end() ? std::string("the end of the file") : quote(keyword.text)));
        joint.endSite = offset(keyword);
        expect("}", "to close End Site");
      } else if (t.text == "}") {
        if (!open.back().haveOffset)
          lex_.fail(t.line, "joint " + quote(joint.name) + " has no OFFSET");
        if (!open.back().haveChild && !joint.endSite)
          lex_.fail(t.line, "joint " + quote(joint.name) + " has no child JOINT and no End Site");
        open.pop_back();
      } else {
        lex_.fail(t.line, "expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint " +
                              quote(joint.name) + ", found " +
                              (t.end() ? std::string("the end of the file") : quote(t.text)));
      }
    }
  }

  void parseChannels(Joint& joint, long line) {
    auto t = lex_.next();
    auto count = detail::toInteger(t.text);
    if (!count || *count < 0 || *count > 6)
      lex_.fail(t.line, "expected a channel count from 0 to 6 after CHANNELS, found " +
                            (t.end() ? std::string("the end of the file") : quote(t.text)));
    for (long long i = 0; i < *count; ++i) {
      auto c = lex_.next();
      auto ch = parseChannelName(c.text);
      if (!ch) {
        if (c.line != line || c.end() || c.text == "JOINT" || c.text == "End" || c.text == "}")
          lex_.fail(line, "CHANNELS " + std::to_string(*count) + " lists " + std::to_string(i) +
                              " channel names");
        lex_.fail(c.line,
                  "expected a channel name (Xposition ... Zrotation), found " + quote(c.text));
      }
      if (std::find(joint.channels.begin(), joint.channels.end(), *ch) != joint.channels.end())
        lex_.fail(c.line, "joint " + quote(joint.name) + " lists " + quote(c.text) + " twice");
      joint.channels.push_back(*ch);
    }
    auto after = lex_.peek();
    if (after.line == line && parseChannelName(after.text))
      lex_.fail(line, "CHANNELS " + std::to_string(*count) + " lists more channel names");
  }

  Lexer& lex_;
  std::vector<Joint> joints_;
  std::unordered_set<std::string> names_;
};

// Reads "Frames: N" and "Frame Time: T", accepting "Frames:" or "Frames :" spellings.
struct MotionHeader {
  long long frames = 0;
  double frameTime = 0;
};

MotionHeader parseMotionHeader(Lexer& lex) {
  MotionHeader h;
  auto t = lex.next();
  if (t.text == "Frames") {
    auto colon = lex.next();
    if (colon.text != ":") lex.fail(colon.line, "expected ':' after Frames");
  } else if (t.text != "Frames:") {
    lex.fail(t.line, "expected 'Frames:' after MOTION, found " +
                         (t.end() ? std::string("the end of the file") : quote(t.text)));
  }
  auto n = lex.next();
  auto count = detail::toInteger(n.text);
  if (!count || *count < 0)
    lex.fail(n.line, "expected a frame count after 'Frames:', found " +
                         (n.end() ? std::string("the end of the file") : quote(n.text)));
  if (*count == 0) lex.fail(n.line, "'Frames: 0': the take has no frames");
  if (*count > kMaxFrames)
    lex.fail(n.line, "frame count " + std::string(n.text) + " is over trajex's limit of " +
                         std::to_string(kMaxFrames) + " frames");
  h.frames = *count;
  auto f = lex.next();
  if (f.text != "Frame") lex.fail(f.line, "expected 'Frame Time:' after the frame count");
  auto time = lex.next();
  if (time.text == "Time") {
    auto colon = lex.next();
    if (colon.text != ":") lex.fail(colon.line, "expected ':' after 'Frame Time'");
  } else if (time.text != "Time:") {
    lex.fail(time.line, "expected 'Frame Time:' after the frame count");
  }
  auto v = lex.next();
  auto value = detail::toDouble(v.text);
  if (!value || !std::isfinite(*value))
    lex.fail(v.line, "expected a frame time in seconds after 'Frame Time:', found " +
                         (v.end() ? std::string("the end of the file") : quote(v.text)));
  if (!(*value >= kMinFrameTime && *value <= kMaxFrameTime))
    lex.fail(v.line,
             "expected a frame time from 1e-06 s (1 MHz) to 3600 s, found " + quote(v.text));
  h.frameTime = *value;
  return h;
}

// The frame lines: one frame per line, `columns` numbers each. Blank lines are skipped.
ChannelMatrix parseFrames(std::string_view text, std::size_t pos, long line, long long frames,
                          int columns, const std::string& name) {
  // Each value needs at least two bytes ("0 "), which bounds what a short file can hold and
  // keeps a huge 'Frames:' header from allocating before the lines are read.
  const std::size_t remaining = text.size() - pos;
  const long long possible =
      static_cast<long long>(remaining / (2 * static_cast<std::size_t>(columns))) + 1;
  const long long rows = std::min(frames, possible);
  checkMemory(static_cast<double>(rows) * columns * sizeof(double), name);
  ChannelMatrix values(rows, columns);
  long long frame = 0;
  const char* p = text.data() + pos;
  const char* const end = text.data() + text.size();
  // The header's last value ends its line; frame lines start on the next one.
  while (p < end && *p != '\n') {
    if (!detail::isBlank(*p)) {
      const char* e = p;
      while (e < end && *e != '\n' && *e != '\r') ++e;
      throw InputError(
          name, line, "unexpected text after the frame time: " + quote(std::string_view(p, e - p)));
    }
    ++p;
  }
  long lastContentLine = line;
  while (p < end) {
    ++p;  // the '\n'
    if (p == end) break;
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (!eol) eol = end;
    const char* q = p;
    while (q < eol && detail::isBlank(*q)) ++q;
    if (q == eol) {
      p = eol;
      continue;
    }
    lastContentLine = line;
    if (frame >= frames)
      throw InputError(name, line,
                       "more frame lines than 'Frames: " + std::to_string(frames) + "'");
    double* row = values.row(frame).data();
    int c = 0;
    while (q < eol) {
      if (c == columns) {
        throw InputError(name, line,
                         "expected " + std::to_string(columns) + " channel values on frame " +
                             std::to_string(frame) + ", found more");
      }
      const char* start = q;
      const char* ptr = detail::parseNumber(q, eol, row[c]);
      if (!ptr || (ptr < eol && !detail::isBlank(*ptr))) {
        const char* tokenEnd = start;
        while (tokenEnd < eol && !detail::isBlank(*tokenEnd)) ++tokenEnd;
        throw InputError(name, line,
                         "expected a number (channel " + std::to_string(c + 1) + " of frame " +
                             std::to_string(frame) + "), found " +
                             quote(std::string_view(start, tokenEnd - start)));
      }
      if (!(std::abs(row[c]) <= kMaxFileValue))
        throw InputError(name, line,
                         "channel " + std::to_string(c + 1) + " of frame " + std::to_string(frame) +
                             (std::isfinite(row[c])
                                  ? " is over " + std::string(kMaxFileValueText) + " in magnitude: "
                                  : std::string(" is not finite: ")) +
                             quote(std::string_view(start, ptr - start)));
      ++c;
      q = ptr;
      while (q < eol && detail::isBlank(*q)) ++q;
    }
    if (c != columns)
      throw InputError(name, line,
                       "expected " + std::to_string(columns) + " channel values on frame " +
                           std::to_string(frame) + ", found " + std::to_string(c));
    ++frame;
    p = eol;
  }
  if (frame < frames)
    throw InputError(name, lastContentLine,
                     "the file ends after " + std::to_string(frame) + " frames; 'Frames:' says " +
                         std::to_string(frames));
  return values;
}

}  // namespace

bool looksLikeBvh(std::string_view head) {
  std::size_t i = 0;
  if (head.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte order mark
  while (i < head.size() && detail::isSpace(head[i])) ++i;
  return head.substr(i, 9) == "HIERARCHY";
}

Take parseBvh(std::string_view text, const std::string& name, Decoding decoding) {
  if (text.empty()) throw InputError(name, 0, "the file is empty; expected a BVH HIERARCHY");
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw InputError(name, detail::lineOf(text, nul),
                     "binary data (a NUL byte) in a BVH text file");
  Lexer lex(text, name);
  std::vector<Joint> joints = HierarchyParser(lex).parse();
  const MotionHeader header = parseMotionHeader(lex);

  int columns = 0;
  for (const Joint& j : joints) columns += static_cast<int>(j.channels.size());
  if (columns == 0) throw InputError(name, 0, "the skeleton has no channels to animate");

  ChannelMatrix values =
      parseFrames(text, lex.position(), lex.line(), header.frames, columns, name);

  Take take;
  try {
    Skeleton probe(joints, LengthUnit{}, AngleUnit::Degrees);
    LengthUnit unit = guessLengthUnit(probe.restHeight());
    take.skeleton = Skeleton(std::move(joints), unit, AngleUnit::Degrees);
    take.motion =
        Motion::fromChannels(take.skeleton, header.frameTime, std::move(values), decoding);
  } catch (const InputError& e) {
    throw InputError(name, 0, e.what());
  }
  take.format = Format::Bvh;
  take.motionPath = name;
  take.skeletonPath = name;
  return take;
}

Take readBvh(const std::string& path, Decoding decoding) {
  const std::string text = detail::readWholeFile(path);
  return parseBvh(text, path, decoding);
}

}  // namespace trajex::core::io
