// The convolution built without FFTW (TRAJEX_FFTW=OFF: Eigen's kissfft does the transforms),
// compiled here a second time from core/src/convolution.cpp, so that the build every user of
// a GPL-free trajex gets is checked even where FFTW is installed. Its FFT path must agree with
// the direct sum, as FFTW's does (filter_test.cpp).

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "convolution_checks.h"
#include "trajex/core/convolution.h"
#include "trajex/core/log_kernel.h"

#ifdef TRAJEX_USE_FFTW
#error "this test is of the convolution without FFTW"
#endif

using namespace trajex::core;

TEST(ConvolutionWithoutFftw, AgreesWithDirect) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 1);
  for (int n : {1001, 20000}) {
    const Trajectories x = trajex::test::randomWalks(n, rng, noise);
    for (double sigma : {12.0, 150.0}) {
      const Kernel k = logKernel({sigma, SigmaUnit::Frames}, 120);
      for (Boundary b : {Boundary::Hold, Boundary::Reflect})
        trajex::test::expectFftMatchesDirect(
            x, k, b, "n=" + std::to_string(n) + " sigma=" + std::to_string(sigma));
    }
  }
}
