#pragma once

// The check that the convolution's FFT path agrees with its direct sum, shared by the FFTW build's
// tests (core/filter_test.cpp) and the build without FFTW (core/convolution_fallback_test.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "trajex/core/convolution.h"
#include "trajex/core/log_kernel.h"

namespace trajex::test {

// Nine channels (three joints) of random walks, ten units a step: an odd count exercises the
// FFT channel that rides alone, the others share complex blocks in pairs.
inline core::Trajectories randomWalks(int frames, std::mt19937& rng,
                                      std::normal_distribution<double>& noise) {
  core::Trajectories x(3, frames);
  double walk = 0;
  for (int c = 0; c < 9; ++c)
    for (int i = 0; i < frames; ++i) x.data()(i, c) = (walk += noise(rng)) * 10;
  return x;
}

// The FFT path within 1e-9 of the direct sum, relative to the signal's size times the kernel's
// total weight (what the sum can reach).
inline void expectFftMatchesDirect(const core::Trajectories& x, const core::Kernel& k,
                                   core::Boundary b, const std::string& context) {
  const double scale = x.data().cwiseAbs().maxCoeff();
  const core::Trajectories d = core::convolve(x, k, b, core::ConvolutionMethod::Direct);
  const core::Trajectories f = core::convolve(x, k, b, core::ConvolutionMethod::Fft);
  double tapScale = 0;
  for (double v : k.taps) tapScale += std::abs(v);
  EXPECT_LT((d.data() - f.data()).cwiseAbs().maxCoeff(), 1e-9 * scale * tapScale) << context;
}

}  // namespace trajex::test
