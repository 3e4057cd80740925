#include "image_output.h"

#include <fmt/core.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <cstdlib>
#include <filesystem>

#include "common.h"
#include "trajex/core/error.h"
#include "trajex/vis/offscreen.h"

namespace trajex::cli {

namespace fs = std::filesystem;

void addImageOutputOptions(CLI::App& cmd, std::string& output, CompareOptions& compare,
                           const std::string& outputHelp) {
  cmd.add_option("-o,--output", output, outputHelp + " (required unless --compare)");
  cmd.add_option("--compare", compare.baseline,
                 "Compare the image with this baseline PNG: exit 0 within --tolerance, else write "
                 "the image (to -o, default ./NAME.actual.png) and its .diff.png and exit 1; "
                 "TRAJEX_UPDATE_BASELINES=1 rewrites a missing or differing baseline");
  cmd.add_option("--tolerance", compare.tolerance,
                 "Largest vtkImageDifference thresholded error that --compare accepts")
      ->check(nonNegativeNumber())
      ->capture_default_str();
  // Checked when the command line is parsed, before anything is loaded or drawn.
  cmd.callback([&cmd, &output, &compare] {
    if (output.empty() && compare.baseline.empty())
      throw CLI::RequiredError("-o,--output (or --compare BASELINE.png)");
    if (cmd.count("--tolerance") > 0 && compare.baseline.empty())
      throw CLI::ValidationError("--tolerance", "applies only with --compare");
  });
}

namespace {

bool updatingBaselines() {
  const char* v = std::getenv("TRAJEX_UPDATE_BASELINES");
  return v && *v && std::string_view(v) != "0";
}

void refuseToOverwrite(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& input : inputs)
    if (!input.empty() && fs::exists(output, ec) && fs::equivalent(output, input, ec))
      throw core::InputError(output, 0, "refusing to overwrite an input file");
}

vis::Image readBaseline(const std::string& path) {
  vis::Image image = vis::readPng(path);
  int d[3];
  image->GetDimensions(d);
  if (d[0] <= 0 || d[1] <= 0 || image->GetNumberOfScalarComponents() < 3)
    throw core::InputError(path, 0, "cannot read the baseline as an RGB PNG");
  return image;
}

std::string sizeOf(vtkImageData* image) {
  int d[3];
  image->GetDimensions(d);
  return fmt::format("{}x{}", d[0], d[1]);
}

}  // namespace

int writeImageOutput(const std::string& output, const CompareOptions& compare, vtkImageData* image,
                     const std::vector<std::string>& inputs, const std::string& what) {
  if (compare.baseline.empty()) {
    refuseToOverwrite(output, inputs);
    vis::writePng(output, image);
    fmt::print("wrote {} ({})\n", output, what);
    return 0;
  }
  const std::string& baseline = compare.baseline;
  // Without -o a failing image goes to the working directory, not beside the baseline: baselines
  // live in the source tree, and a failed run's leftovers do not belong there.
  const fs::path o = output.empty() ? fs::path(baseline).stem().string() + ".actual.png" : output;
  const std::string actual = o.string();
  const std::string diff =
      (o.parent_path() / (output.empty() ? fs::path(baseline).stem().string() + ".diff.png"
                                         : o.stem().string() + ".diff.png"))
          .string();
  std::vector<std::string> protectedPaths = inputs;
  protectedPaths.push_back(baseline);
  for (const std::string& path : {actual, diff}) refuseToOverwrite(path, protectedPaths);
  const bool update = updatingBaselines();
  // A difference image beside the image says the comparison failed: one left from an earlier
  // run goes before this one writes anything.
  auto removeStaleDiff = [&] {
    std::error_code ec;
    if (fs::is_regular_file(diff, ec)) fs::remove(diff, ec);
  };

  // A blank image would match a blank baseline, and is never what a test means to draw.
  const double variance = vis::greyVariance(image);
  if (variance < vis::kBlankGreyVariance) {
    removeStaleDiff();
    vis::writePng(actual, image);
    fmt::print(stderr,
               "trajex: {}: the image is blank (grey variance {:.1f}, below {}); wrote {}\n",
               baseline, variance, vis::kBlankGreyVariance, actual);
    return 1;
  }
  if (!update && !fs::exists(baseline))
    throw core::InputError(baseline, 0,
                           "no such baseline (TRAJEX_UPDATE_BASELINES=1 writes it; look at it "
                           "before committing it)");

  vis::ImageComparison c;
  std::string problem;
  try {
    const vis::Image expected = readBaseline(baseline);
    c = vis::compareImages(image, expected);
    if (!c.sameSize)
      problem = fmt::format("the image is {} but the baseline {}", sizeOf(image), sizeOf(expected));
    else if (c.error > compare.tolerance)
      problem = fmt::format("image error {:.3f} above tolerance {}", c.error, compare.tolerance);
  } catch (const core::InputError& e) {
    if (!update) throw;  // unreadable: the user's to fix
    problem = e.message();
  }

  removeStaleDiff();
  if (problem.empty()) {
    if (!output.empty()) vis::writePng(output, image);
    fmt::print("matches baseline {} (image error {:.3f}, tolerance {}; {}){}\n", baseline, c.error,
               compare.tolerance, what, output.empty() ? "" : "; wrote " + output);
    return 0;
  }
  if (update) {
    refuseToOverwrite(baseline, inputs);
    if (!output.empty()) vis::writePng(output, image);
    vis::writePng(baseline, image);
    fmt::print("updated baseline {} ({}); look at it before committing it\n", baseline, problem);
    return 0;
  }
  vis::writePng(actual, image);
  std::string written = "actual " + actual;
  if (c.difference) {
    vis::writePng(diff, c.difference);
    written += ", difference " + diff;
  }
  fmt::print(stderr, "trajex: the image ({}) differs from baseline {}: {}; wrote {}\n", what,
             baseline, problem, written);
  return 1;
}

}  // namespace trajex::cli
