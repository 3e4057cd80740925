// Segment files: trajex's own segments (CSV, JSON) and label files of other tools.

#include "trajex/segmentation/segments_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "trajex/core/error.h"
#include "trajex/core/io/text_file.h"

namespace trajex::segmentation {

namespace {
// A label as one CSV field: on one line (line breaks become spaces, so the file reads back line
// by line), quoted as RFC 4180 has it, quotes doubled, when it holds a comma or quote.
std::string csvField(std::string text) {
  std::replace(text.begin(), text.end(), '\r', ' ');
  std::replace(text.begin(), text.end(), '\n', ' ');
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}
}  // namespace

std::string formatSegmentsCsv(const std::vector<Segment>& segments, double frameTime) {
  std::ostringstream out;
  out.precision(10);
  out << "segment,start_frame,end_frame,start_s,end_s,score,label\n";
  for (std::size_t i = 0; i < segments.size(); ++i)
    out << i << ',' << segments[i].first << ',' << segments[i].last << ','
        << segments[i].first * frameTime << ',' << segments[i].last * frameTime << ','
        << segments[i].score << ',' << csvField(segments[i].label) << '\n';
  return out.str();
}

std::string formatSegmentsJson(const std::vector<Segment>& segments, double frameTime,
                               const std::string& file, const nlohmann::json& extra) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < segments.size(); ++i)
    list.push_back({{"segment", i},
                    {"start_frame", segments[i].first},
                    {"end_frame", segments[i].last},
                    {"start_s", segments[i].first * frameTime},
                    {"end_s", segments[i].last * frameTime},
                    {"score", segments[i].score},
                    {"label", segments[i].label}});
  nlohmann::json out = {{"file", file}};
  if (extra.is_object()) out.update(extra);
  out["frames_are_zero_based"] = true;
  out["segments"] = std::move(list);
  // Bytes that are not UTF-8 (a file name from another system) are replaced, not an error.
  return out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

namespace {
std::vector<std::vector<std::string>> parseCsv(const std::string& text, const std::string& path,
                                               const std::string& header) {
  std::istringstream in(text);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (line.rfind(header, 0) != 0)
        throw core::InputError(path, 1, "expected the header " + header + ",...");
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    fields.push_back(std::to_string(number));  // the line, for errors
    rows.push_back(std::move(fields));
  }
  return rows;
}

// A frame number from `lowest` to one below the largest int, so that the frame count (the last
// end frame + 1) and the cut after a frame (frame − 1) are ints too.
int frameNumber(const std::string& path, const std::vector<std::string>& row, std::size_t i,
                const char* what, int lowest) {
  constexpr int highest = std::numeric_limits<int>::max() - 1;
  const long line = std::stol(row.back());
  if (i + 1 >= row.size())
    throw core::InputError(path, line, std::string("expected a ") + what + " column");
  try {
    std::size_t used = 0;
    const int v = std::stoi(row[i], &used);
    if (used != row[i].size() || v < lowest || v > highest)
      throw core::InputError("not a frame number");
    return v;
  } catch (const std::exception&) {
    throw core::InputError(path, line,
                           std::string("expected a whole ") + what + " from " +
                               std::to_string(lowest) + " to " + std::to_string(highest) +
                               ", found '" + row[i] + "'");
  }
}

// A finite number in an optional column (absent columns are fine: older files lack them).
void checkNumber(const std::string& path, const std::vector<std::string>& row, std::size_t i,
                 const char* what) {
  if (i + 1 >= row.size()) return;
  const std::string& text = row[i];
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty() || !std::isfinite(v))
    throw core::InputError(path, std::stol(row.back()),
                           std::string("expected a finite ") + what + ", found '" + text + "'");
}

// The start and end frames of a row, the end not before the start.
int endFrame(const std::string& path, const std::vector<std::string>& row, std::size_t start,
             int lowest) {
  const int first = frameNumber(path, row, start, "start_frame", lowest);
  const int last = frameNumber(path, row, start + 1, "end_frame", lowest);
  if (last < first)
    throw core::InputError(path, std::stol(row.back()),
                           "the segment ends (frame " + std::to_string(last) +
                               ") before it starts (frame " + std::to_string(first) + ")");
  return last;
}

std::string readCsvText(const std::string& path) {
  return core::io::readTextFile(path, core::io::kMaxSidecarBytes, "a CSV table");
}
}  // namespace

std::vector<int> readPredictedCuts(const std::string& path, int* frames) {
  return parsePredictedCuts(readCsvText(path), path, frames);
}

std::vector<int> parsePredictedCuts(const std::string& text, const std::string& path, int* frames) {
  const auto rows = parseCsv(text, path, "segment,start_frame,end_frame");
  std::vector<int> ends;
  for (const auto& r : rows) {
    ends.push_back(endFrame(path, r, 1, 0));
    checkNumber(path, r, 3, "start_s");
    checkNumber(path, r, 4, "end_s");
    checkNumber(path, r, 5, "score");
  }
  std::sort(ends.begin(), ends.end());
  if (frames) *frames = ends.empty() ? 0 : ends.back() + 1;
  if (!ends.empty()) ends.pop_back();  // the last segment ends with the take
  return ends;
}

std::vector<int> readTruthCuts(const std::string& path, const std::string& trial, int* frames) {
  return parseTruthCuts(readCsvText(path), path, trial, frames);
}

std::map<std::string, std::vector<int>> readLabels(const std::string& path) {
  return parseLabels(readCsvText(path), path);
}

std::map<std::string, std::vector<int>> parseLabels(const std::string& text,
                                                    const std::string& path) {
  std::map<std::string, std::vector<int>> trials;
  for (const auto& r : parseCsv(text, path, "trial,segment,label,start_frame,end_frame"))
    trials[r[0]].push_back(endFrame(path, r, 3, 1));
  for (auto& [trial, ends] : trials) std::sort(ends.begin(), ends.end());
  return trials;
}

std::vector<int> parseTruthCuts(const std::string& text, const std::string& path,
                                const std::string& trial, int* frames) {
  const auto trials = parseLabels(text, path);
  const auto found = trials.find(trial);
  if (found == trials.end())
    throw core::InputError(path, 0, "no segments for trial '" + trial + "'");
  const std::vector<int>& ends = found->second;
  if (frames) *frames = ends.back();
  std::vector<int> cuts;
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) cuts.push_back(ends[i] - 1);
  return cuts;
}

}  // namespace trajex::segmentation
