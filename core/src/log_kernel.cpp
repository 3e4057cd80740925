#include "trajex/core/log_kernel.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "trajex/core/error.h"

namespace trajex::core {

Sigma Sigma::parse(std::string_view text) {
  const std::string original(text);
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  double v = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr == text.data())
    throw InputError("expected a filter width such as 0.5s or 6f, found '" + original + "'");
  std::string_view unit(ptr, text.data() + text.size() - ptr);
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  Sigma s;
  s.value = v;
  if (unit == "s" || unit == "sec" || unit == "seconds")
    s.unit = SigmaUnit::Seconds;
  else if (unit == "f" || unit == "frames" || unit == "frame")
    s.unit = SigmaUnit::Frames;
  else if (unit.empty())
    throw InputError("the filter width '" + original +
                     "' needs a unit: s (seconds) or f (frames), e.g. 0.5s or 6f");
  else
    throw InputError("unknown unit '" + std::string(unit) + "' in filter width '" + original +
                     "'; expected s (seconds) or f (frames)");
  if (!(v > 0) || !std::isfinite(v))
    throw InputError("the filter width must be a positive number, found '" + original + "'");
  return s;
}

std::string Sigma::toString() const {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr) + (unit == SigmaUnit::Seconds ? "s" : "f");
}

double Kernel::sum() const {
  return std::accumulate(taps.begin(), taps.end(), 0.0);
}

int truncationRadius(double sigmaFrames) {
  return std::max(1, static_cast<int>(std::ceil(5.0 * sigmaFrames)));
}

namespace {
std::string number(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 3);
  return std::string(buf, r.ptr);
}

void checkSigma(const Sigma& sigma, double fps) {
  if (!(sigma.value > 0) || !std::isfinite(sigma.value))
    throw InputError("the filter width must be positive");
  if (!(fps > 0) || !std::isfinite(fps)) throw InputError("the frame rate must be positive");
  if (!(sigma.frames(fps) >= kMinSigmaFrames)) {
    const Sigma smallest{sigma.unit == SigmaUnit::Frames ? kMinSigmaFrames : kMinSigmaFrames / fps,
                         sigma.unit};
    throw InputError("the filter width " + sigma.toString() + " is below the smallest one trajex " +
                     "can sample, " + number(smallest.value) +
                     (sigma.unit == SigmaUnit::Frames ? "f" : "s") + " (" +
                     number(kMinSigmaFrames) + " frames at " + number(fps) +
                     " fps): a narrower Gaussian has no weight left one frame away");
  }
  if (sigma.frames(fps) > 1e6)
    throw InputError("the filter width " + sigma.toString() + " is over a million frames");
}
}  // namespace

void checkFilterWidth(const Sigma& sigma, double fps, int frames) {
  checkSigma(sigma, fps);
  if (sigma.frames(fps) > std::max(frames, 1))
    throw InputError("the filter width " + sigma.toString() + " (" + number(sigma.frames(fps)) +
                     " frames) is longer than the take (" + std::to_string(frames) + " frames)");
}

Kernel gaussianKernel(double sigmaFrames) {
  Kernel k;
  k.radius = truncationRadius(sigmaFrames);
  k.taps.resize(2 * k.radius + 1);
  for (int m = -k.radius; m <= k.radius; ++m)
    k.taps[m + k.radius] = std::exp(-0.5 * m * m / (sigmaFrames * sigmaFrames));
  const double total = k.sum();
  for (double& t : k.taps) t /= total;
  return k;
}

Kernel seedKernel(const Sigma& sigma, double fps) {
  checkSigma(sigma, fps);
  Kernel k;
  k.radius = truncationRadius(sigma.frames(fps));
  k.taps.resize(2 * k.radius + 1);
  // Frames: t and σ in frames, plain samples. Seconds: t and σ in seconds, weighted by Δt.
  const bool seconds = sigma.unit == SigmaUnit::Seconds;
  const double s = sigma.value;
  const double dt = seconds ? 1.0 / fps : 1.0;
  for (int m = -k.radius; m <= k.radius; ++m) {
    const double t = m * dt;
    const double log = (t * t - 2 * s * s) / (s * s * s * s) * std::exp(-t * t / (2 * s * s));
    k.taps[k.radius + m] = -log * (seconds ? dt : 1.0);
  }
  return k;
}

Kernel logKernel(const Sigma& sigma, double fps) {
  checkSigma(sigma, fps);
  Kernel k;
  k.radius = truncationRadius(sigma.frames(fps));
  const int n = 2 * k.radius + 1;
  const double s = sigma.seconds(fps);
  const double dt = 1.0 / fps;
  std::vector<double> gauss(n);
  k.taps.resize(n);
  for (int m = -k.radius; m <= k.radius; ++m) {
    const double t = m * dt;
    const double g = std::exp(-t * t / (2 * s * s)) / (std::sqrt(2 * std::numbers::pi) * s) * dt;
    gauss[k.radius + m] = g;
    k.taps[k.radius + m] = (t * t - s * s) / (s * s * s * s) * g;
  }
  // Sampling and truncation leave a small mean; remove it with the Gaussian itself (keeps the
  // kernel symmetric and smooth), then fix the second moment so quadratics are exact.
  const double c = k.sum() / std::accumulate(gauss.begin(), gauss.end(), 0.0);
  double moment = 0;
  for (int i = 0; i < n; ++i) {
    k.taps[i] -= c * gauss[i];
    const double t = (i - k.radius) * dt;
    moment += t * t * k.taps[i];
  }
  for (double& v : k.taps) v *= 2.0 / moment;
  return k;
}

}  // namespace trajex::core
