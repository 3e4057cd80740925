#pragma once

// Convolution of whole trajectories with a symmetric kernel, with explicit boundary handling.
// Short kernels are applied directly; long ones through the FFT (Eigen's FFT module), so the cost
// per sample stops growing with σ. Both give the same result to rounding (about 1e-12 of the
// signal's magnitude).

#include <span>

#include "trajex/core/choices.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/trajectories.h"

namespace trajex::core {

// How samples before the first and after the last frame are made up.
enum class Boundary {
  Hold,     // the end value repeats: x[−k] = x[0]
  Mirror,   // even reflection about the end sample: x[−k] = x[k]
  Linear,   // the end's straight-line trend continues (slope fitted over the 5 end samples)
  Reflect,  // odd (point) reflection about the end sample: x[−k] = 2·x[0] − x[k]. Keeps value,
            // slope and curvature sign continuous, so a zero-mean kernel gives exactly zero at
            // the end sample: filtered clips neither jump nor ring at their ends. The default.
};

using BoundaryRow = ChoiceRow<Boundary>;
inline constexpr BoundaryRow kBoundaries[] = {
    {Boundary::Reflect, "reflect", "odd reflection about the end sample (no jump, no ringing)"},
    {Boundary::Hold, "hold", "the end value repeats"},
    {Boundary::Mirror, "mirror", "even reflection about the end sample"},
    {Boundary::Linear, "linear", "the end's straight-line trend continues"},
};
template <>
struct Choices<Boundary> {
  static constexpr std::string_view what = "boundary";
  static std::span<const BoundaryRow> rows() { return kBoundaries; }
};

enum class ConvolutionMethod { Auto, Direct, Fft };

// Kernels up to this radius are applied directly by Auto; longer ones by FFT.
inline constexpr int kDirectRadiusLimit = 8;  // measured crossover (bench/filter_bench)

// y = x ⊗ kernel over the whole signal (same length as x).
void convolve(std::span<const double> x, const Kernel& kernel, Boundary boundary,
              std::span<double> y, ConvolutionMethod method = ConvolutionMethod::Auto);

// Every channel (joint × x/y/z) of the trajectories, frames [first, first + count).
Trajectories convolve(const Trajectories& in, const Kernel& kernel, Boundary boundary,
                      ConvolutionMethod method = ConvolutionMethod::Auto, int first = 0,
                      int count = -1);

}  // namespace trajex::core
