// The convolution built without FFTW (TRAJEX_FFTW=OFF: Eigen's kissfft does the transforms),
// compiled here a second time from core/src/convolution.cpp, so that the build every user of
// a GPL-free trajex gets is checked even where FFTW is installed. Its FFT path must agree with
// the direct sum, as FFTW's does (filter_test.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
    // Nine channels: pairs of them share a complex block, the last one rides alone.
    Trajectories x(3, n);
    double walk = 0;
    for (int c = 0; c < 9; ++c)
      for (int i = 0; i < n; ++i) x.data()(i, c) = (walk += noise(rng)) * 10;
    const double scale = x.data().cwiseAbs().maxCoeff();
    for (double sigma : {12.0, 150.0}) {
      const Kernel k = logKernel({sigma, SigmaUnit::Frames}, 120);
      double tapScale = 0;
      for (double v : k.taps) tapScale += std::abs(v);
      for (Boundary b : {Boundary::Hold, Boundary::Reflect}) {
        const Trajectories d = convolve(x, k, b, ConvolutionMethod::Direct);
        const Trajectories f = convolve(x, k, b, ConvolutionMethod::Fft);
        EXPECT_LT((d.data() - f.data()).cwiseAbs().maxCoeff(), 1e-9 * scale * tapScale)
            << "n=" << n << " sigma=" << sigma;
      }
    }
  }
}
