#pragma once

// Laplacian-of-Gaussian kernels for filtering joint trajectories. Two families:
//
// "seed" — the kernel of the exaggeration paper, used as s = j ⊗ −LoG_σ:
//     LoG_σ(t) = (t² − 2σ²)/σ⁴ · e^{−t²/2σ²}
//   It is not zero-mean: its integral is −√(2π)/σ, so −LoG_σ passes a scaled copy of the
//   trajectory (DC gain g(σ)) plus a high-pass part. After translating the result so it starts
//   where the joint starts, the curve is roughly j(a) + g(σ)·(j(t) − j(a)) + sharpening; this is
//   why end points for varying σ fall near a line through the start (see endpoint_fit.h).
//   Units matter. With σ in *frames* the kernel is sampled at integer t (frames) and summed as
//   is — the paper's convention: for σ in [0.4, 1.0] frames the sampled DC gain falls from about
//   10.2 to 2.5. With σ in *seconds* t is in seconds and the sum is weighted by the frame time
//   (a Riemann sum of the continuous convolution), DC gain ≈ √(2π)/σ.
//
// "LoG" — the standard Laplacian of Gaussian, the second derivative of a normalised Gaussian:
//     G''_σ(t) = (t² − σ²)/σ⁴ · e^{−t²/2σ²} / (√(2π) σ)
//   in seconds (t, σ in s; taps weighted by the frame time, so x ⊗ G'' is in length/s²). The
//   sampled taps are corrected to be exactly zero-mean (constants give 0) and to have second
//   moment Σ (m·Δt)² k_m = 2 (a quadratic a·t² gives exactly 2a), so lines pass unchanged
//   through the cartoon filter x* = x − A·(x ⊗ G''). For x = sin ωt, x ⊗ G'' ≈ −ω² e^{−ω²σ²/2} x
//   and the cartoon filter multiplies each frequency by 1 + A ω² e^{−ω²σ²/2} (A in s²).
//
// Both kernels are symmetric and truncated at |t| ≤ 5σ (radius ⌈5σ⌉ frames, at least 1): beyond
// it the Gaussian factor is below e^{−12.5} ≈ 4e-6, so the zero-mean and second-moment
// corrections of the LoG kernel change it by well under 0.1 % (at 4σ, SciPy's choice, the
// t²-weighted tail alone would move its amplitude by about 1 %).

#include <string>
#include <string_view>
#include <vector>

namespace trajex::core {

enum class SigmaUnit { Frames, Seconds };

struct Sigma {
  double value = 0.5;
  SigmaUnit unit = SigmaUnit::Seconds;

  double frames(double fps) const { return unit == SigmaUnit::Frames ? value : value * fps; }
  double seconds(double fps) const { return unit == SigmaUnit::Seconds ? value : value / fps; }
  // "0.5s", "0.5 s", "6f", "6 frames". A bare number is rejected: the unit must be explicit.
  // Throws InputError with a message that says what was expected.
  static Sigma parse(std::string_view text);
  std::string toString() const;
};

// A symmetric kernel: taps[radius + m] is the weight of offset m, for m in [−radius, radius].
struct Kernel {
  std::vector<double> taps;
  int radius = 0;

  double at(int m) const { return taps[radius + m]; }
  double sum() const;  // the DC gain
};

int truncationRadius(double sigmaFrames);

// The narrowest width the kernels can sample: at 0.25 frames the Gaussian one frame away is
// e^-8 ≈ 3e-4 of its peak; much narrower and every tap but the centre underflows, so the LoG
// kernel's normalisation divides by zero. Both kernels refuse narrower widths (InputError).
inline constexpr double kMinSigmaFrames = 0.25;

// A width trajex can filter a take of `frames` frames with: from kMinSigmaFrames up to the
// take's length (a wider Gaussian sees only the boundary's made-up samples). InputError if not.
void checkFilterWidth(const Sigma& sigma, double fps, int frames);

// A normalised Gaussian of σ frames (taps summing to 1, truncated at truncationRadius), for
// smoothing per-frame signals with `convolve`.
Kernel gaussianKernel(double sigmaFrames);

// −LoG_σ of the paper, sampled as described above (σ in frames or seconds).
Kernel seedKernel(const Sigma& sigma, double fps);

// G''_σ, zero-mean and second-moment normalised, in 1/s².
Kernel logKernel(const Sigma& sigma, double fps);

}  // namespace trajex::core
