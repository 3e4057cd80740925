#include <algorithm>
#include <charconv>
#include <cstring>
#include <unordered_map>

#include "text.h"
#include "trajex/core/io/asf_amc.h"
#include "trajex/core/limits.h"

namespace trajex::core::io {

using detail::quote;

namespace {

struct LineView {
  const char* begin;
  const char* end;
};

class AmcParser {
 public:
  AmcParser(std::string_view text, const std::string& name, const Skeleton& skeleton)
      : text_(text), name_(name), skeleton_(skeleton) {
    for (int j = 0; j < skeleton.jointCount(); ++j) {
      byName_.emplace(skeleton.name(j), j);
    }
  }

  ChannelMatrix parse(AngleUnit& valuesUnit) {
    valuesUnit = skeleton_.angleUnit();
    const int columns = skeleton_.channelCount();
    std::vector<double> values;
    std::vector<double> row(columns, 0.0);
    std::vector<int> seenInFrame(skeleton_.jointCount(), -1);
    std::vector<int> lineOrder;  // joint of each line of the first frame, to predict the rest
    long long frame = -1;        // 0-based index of the frame being read
    long long expectedNumber = 0;
    int linesInFrame = 0;
    long frameLine = 0;

    auto finishFrame = [&](long atLine) {
      if (frame < 0) return;
      for (int j = 0; j < skeleton_.jointCount(); ++j)
        if (!skeleton_.joint(j).channels.empty() && seenInFrame[j] != frame)
          throw InputError(name_, frameLine,
                           "frame " + std::to_string(expectedNumber - 1) +
                               " has no line for bone " + quote(skeleton_.name(j)) +
                               " (the frame ends on line " + std::to_string(atLine) + ")");
      values.insert(values.end(), row.begin(), row.end());
    };

    const char* p = text_.data();
    const char* const end = p + text_.size();
    long line = 0;
    while (p < end) {
      ++line;
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
      if (!eol) eol = end;
      const char* q = p;
      const char* lineEnd = eol;
      p = eol < end ? eol + 1 : end;
      while (q < lineEnd && detail::isBlank(*q)) ++q;
      while (lineEnd > q && detail::isBlank(lineEnd[-1])) --lineEnd;
      if (q == lineEnd || *q == '#') continue;
      if (*q == ':') {
        if (frame >= 0)
          throw InputError(name_, line,
                           "header keyword " + quote(std::string_view(q, lineEnd - q)) +
                               " after the first frame");
        std::string_view key(q, lineEnd - q);
        if (key == ":RADIANS" || key == ":radians") valuesUnit = AngleUnit::Radians;
        if (key == ":DEGREES" || key == ":degrees") valuesUnit = AngleUnit::Degrees;
        continue;  // :FULLY-SPECIFIED and others carry nothing we need
      }
      if (*q >= '0' && *q <= '9') {
        // A frame number on its own line.
        long long number = 0;
        auto [ptr, ec] = std::from_chars(q, lineEnd, number);
        if (ec != std::errc() || ptr != lineEnd)
          throw InputError(name_, line,
                           "expected a frame number or a bone line, found " +
                               quote(std::string_view(q, lineEnd - q)));
        if (number > kMaxFrameNumber)
          throw InputError(name_, line, "frame number " + std::to_string(number) + " is too large");
        if (frame >= 0 && number != expectedNumber)
          throw InputError(name_, line,
                           "expected frame number " + std::to_string(expectedNumber) + ", found " +
                               std::to_string(number));
        finishFrame(line);
        if (frame >= 0 && values.size() / columns >= static_cast<std::size_t>(kMaxFrames))
          throw InputError(name_, line,
                           "more than trajex's limit of " + std::to_string(kMaxFrames) + " frames");
        if (values.size() * sizeof(double) > budget_)
          checkMemory(static_cast<double>(values.size() * sizeof(double)), name_);
        ++frame;
        expectedNumber = number + 1;
        linesInFrame = 0;
        frameLine = line;
        if (frame == 1 && values.capacity() < 2 * static_cast<std::size_t>(columns)) {
          // Estimate the frame count from the first frame's size.
          const std::size_t frameBytes = std::max<std::size_t>(
              1, static_cast<std::size_t>(q - text_.data()) - firstFrameStart_);
          const std::size_t estimate = (text_.size() / frameBytes + 2) * columns;
          checkMemory(static_cast<double>(estimate * sizeof(double)), name_);
          values.reserve(estimate);
        }
        if (frame == 0) firstFrameStart_ = static_cast<std::size_t>(q - text_.data());
        continue;
      }
      if (frame < 0)
        throw InputError(name_, line,
                         "expected a frame number before the first bone line, found " +
                             quote(std::string_view(q, lineEnd - q)));
      // Bone line: name, then its dof values.
      const char* nameEnd = q;
      while (nameEnd < lineEnd && !detail::isBlank(*nameEnd)) ++nameEnd;
      const std::string_view boneName(q, nameEnd - q);
      int joint = -1;
      if (linesInFrame < static_cast<int>(lineOrder.size())) {
        const int predicted = lineOrder[linesInFrame];
        if (skeleton_.name(predicted) == boneName) joint = predicted;
      }
      if (joint < 0) {
        auto it = byName_.find(boneName);
        if (it == byName_.end())
          throw InputError(name_, line, "unknown bone " + quote(boneName) + " (not in the ASF)");
        joint = it->second;
      }
      if (seenInFrame[joint] == frame)
        throw InputError(name_, line,
                         "bone " + quote(boneName) + " appears twice in frame " +
                             std::to_string(expectedNumber - 1));
      seenInFrame[joint] = static_cast<int>(frame);
      if (frame == 0) lineOrder.push_back(joint);
      ++linesInFrame;

      const int want = static_cast<int>(skeleton_.joint(joint).channels.size());
      double* out = row.data() + skeleton_.channelOffset(joint);
      const char* v = nameEnd;
      int got = 0;
      while (true) {
        while (v < lineEnd && detail::isBlank(*v)) ++v;
        if (v >= lineEnd) break;
        if (got == want)
          throw InputError(name_, line,
                           "bone " + quote(boneName) + " has " + std::to_string(want) +
                               " dofs, found more values");
        const char* start = v;
        const char* ptr = detail::parseNumber(v, lineEnd, out[got]);
        if (!ptr || (ptr < lineEnd && !detail::isBlank(*ptr))) {
          const char* tokenEnd = start;
          while (tokenEnd < lineEnd && !detail::isBlank(*tokenEnd)) ++tokenEnd;
          throw InputError(name_, line,
                           "expected a number for bone " + quote(boneName) + ", found " +
                               quote(std::string_view(start, tokenEnd - start)));
        }
        if (!(std::abs(out[got]) <= kMaxFileValue))
          throw InputError(name_, line,
                           "value " + std::to_string(got + 1) + " of bone " + quote(boneName) +
                               (std::isfinite(out[got])
                                    ? " is over " + std::string(kMaxFileValueText) + " in magnitude"
                                    : std::string(" is not finite")));
        ++got;
        v = ptr;
      }
      if (got != want)
        throw InputError(name_, line,
                         "bone " + quote(boneName) + " has " + std::to_string(want) +
                             " dofs, found " + std::to_string(got) + " values");
    }
    if (frame < 0)
      throw InputError(name_, line, "no frames: expected a frame number followed by bone lines");
    finishFrame(line);
    const Eigen::Index frames = static_cast<Eigen::Index>(values.size() / std::max(columns, 1));
    ChannelMatrix m = Eigen::Map<const ChannelMatrix>(values.data(), frames, columns);
    return m;
  }

 private:
  static constexpr long long kMaxFrameNumber = 1'000'000'000'000LL;

  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::string_view text_;
  const std::string& name_;
  const Skeleton& skeleton_;
  std::unordered_map<std::string, int, Hash, std::equal_to<>> byName_;
  std::size_t firstFrameStart_ = 0;
  const std::size_t budget_ = memoryBudget();
};

}  // namespace

bool looksLikeAmc(std::string_view head) {
  return head.find(":FULLY-SPECIFIED") != std::string_view::npos ||
         head.find(":DEGREES") != std::string_view::npos ||
         head.find(":RADIANS") != std::string_view::npos;
}

Motion parseAmc(std::string_view text, const std::string& name, const Skeleton& skeleton,
                double fps, Decoding decoding) {
  if (!(fps >= 1 / kMaxFrameTime && fps <= 1 / kMinFrameTime))
    throw InputError(name, 0, "the frame rate must be from 1/3600 to 1e6 frames per second");
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
  if (text.empty()) throw InputError(name, 0, "the file is empty; expected AMC frames");
  if (skeleton.channelCount() == 0)
    throw InputError(name, 0, "the skeleton has no dofs, so an AMC file has nothing to animate");
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw InputError(name, detail::lineOf(text, nul),
                     "binary data (a NUL byte) in an AMC text file");
  AngleUnit unit;
  ChannelMatrix values = AmcParser(text, name, skeleton).parse(unit);
  if (unit != skeleton.angleUnit()) {
    // The skeleton's unit governs raw values: convert the rotation columns.
    const double k = unit == AngleUnit::Radians ? radToDeg(1.0) : degToRad(1.0);
    for (int j = 0; j < skeleton.jointCount(); ++j) {
      const auto& ch = skeleton.joint(j).channels;
      for (int c = 0; c < static_cast<int>(ch.size()); ++c)
        if (isRotation(ch[c])) values.col(skeleton.channelOffset(j) + c) *= k;
    }
  }
  return Motion::fromChannels(skeleton, 1.0 / fps, std::move(values), decoding);
}

Take readAsfAmc(const std::string& asfPath, const std::string& amcPath, double fps,
                Decoding decoding) {
  Take take;
  take.skeleton = readAsf(asfPath);
  take.motion = parseAmc(detail::readWholeFile(amcPath), amcPath, take.skeleton, fps, decoding);
  take.format = Format::AsfAmc;
  take.motionPath = amcPath;
  take.skeletonPath = asfPath;
  return take;
}

}  // namespace trajex::core::io
