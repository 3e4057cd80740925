#include "trajex/core/convolution.h"

#include <algorithm>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef TRAJEX_USE_FFTW
#define EIGEN_FFTW_DEFAULT
#include <fftw3.h>

#include <mutex>
#endif
#include <unsupported/Eigen/FFT>

namespace trajex::core {

namespace {

// Least-squares slope of the first (or, reversed, last) few samples.
double endSlope(std::span<const double> x, bool atEnd) {
  const int n = static_cast<int>(x.size());
  const int w = std::min(n, 5);
  if (w < 2) return 0;
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (int i = 0; i < w; ++i) {
    const double t = i;
    const double v = atEnd ? x[n - w + i] : x[i];
    st += t;
    sx += v;
    stt += t * t;
    stx += t * v;
  }
  return (w * stx - st * sx) / (w * stt - st * st);
}

// x extended by `r` made-up samples on each side.
void pad(std::span<const double> x, int r, Boundary boundary, std::vector<double>& out) {
  const int n = static_cast<int>(x.size());
  out.resize(static_cast<std::size_t>(n) + 2 * r);
  std::copy(x.begin(), x.end(), out.begin() + r);
  const double first = x[0];
  const double last = x[n - 1];
  const double slopeFirst = boundary == Boundary::Linear ? endSlope(x, false) : 0;
  const double slopeLast = boundary == Boundary::Linear ? endSlope(x, true) : 0;
  // Index reflected into [0, n) for the even mirror (period 2n − 2).
  auto mirror = [n](long i) {
    if (n == 1) return 0L;
    const long period = 2L * (n - 1);
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - i;
  };
  for (int k = 1; k <= r; ++k) {
    double before = first;
    double after = last;
    switch (boundary) {
      case Boundary::Hold:
        break;
      case Boundary::Mirror:
        before = x[mirror(-k)];
        after = x[mirror(static_cast<long>(n) - 1 + k)];
        break;
      case Boundary::Linear:
        before = first - k * slopeFirst;
        after = last + k * slopeLast;
        break;
      case Boundary::Reflect:
        before = 2 * first - x[std::min(k, n - 1)];
        after = 2 * last - x[std::max(n - 1 - k, 0)];
        break;
    }
    out[r - k] = before;
    out[r + n - 1 + k] = after;
  }
}

void direct(const std::vector<double>& p, const Kernel& kernel, std::span<double> y) {
  const int r = kernel.radius;
  const std::size_t n = y.size();
  const double* base = p.data() + r;
  const double k0 = kernel.at(0);
  // Blocks small enough to stay in cache; within a block, one pass per tap keeps the inner loop
  // a vectorisable axpy over contiguous memory.
  constexpr std::size_t kBlock = 2048;
  double* __restrict out = y.data();
  for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
    const std::size_t len = std::min(n, b0 + kBlock) - b0;
    double* __restrict yb = out + b0;
    const double* __restrict xb = base + b0;
    for (std::size_t i = 0; i < len; ++i) yb[i] = k0 * xb[i];
    for (int m = 1; m <= r; ++m) {
      const double km = kernel.at(m);
      const double* __restrict before = xb - m;
      const double* __restrict after = xb + m;
      for (std::size_t i = 0; i < len; ++i) yb[i] += km * (before[i] + after[i]);
    }
  }
}

// FFTW's planner (which Eigen's FFT calls when a transform size is first used, and again when
// its plans are destroyed) is not thread-safe unless told so, and batches filter several takes
// at once.
void makeFftPlanningThreadSafe() {
#ifdef TRAJEX_USE_FFTW
  static std::once_flag once;
  std::call_once(once, [] { fftw_make_planner_thread_safe(); });
#endif
}

// Overlap-save FFT convolution of one or two padded channels at once: two real signals ride in
// one complex transform (real and imaginary parts), since a symmetric kernel's spectrum is real.
// Blocks of a power-of-two size several times the kernel length keep the transforms small and
// in cache; each block yields size − 2·radius outputs.
class FftConvolver {
 public:
  FftConvolver(const Kernel& kernel, int paddedLength) : radius_(kernel.radius) {
    makeFftPlanningThreadSafe();
    int size = 1024;
    while (size < 4 * (2 * radius_ + 1)) size *= 2;
    int whole = 1;
    while (whole < paddedLength) whole *= 2;
    size_ = std::min(size, whole);
    std::vector<std::complex<double>> k(size_, 0.0);
    k[0] = kernel.at(0);
    for (int m = 1; m <= radius_; ++m) k[m] = k[size_ - m] = kernel.at(m);
    std::vector<std::complex<double>> spectrum;
    fft_.fwd(spectrum, k);
    spectrum_.resize(size_);
    for (int i = 0; i < size_; ++i) spectrum_[i] = spectrum[i].real();  // symmetric kernel
    in_.resize(size_);
    freq_.resize(size_);
    out_.resize(size_);
  }

  // a (and b) are padded by radius on each side; ya (and yb) receive the unpadded outputs.
  void run(const std::vector<double>& a, const std::vector<double>* b, std::span<double> ya,
           std::span<double> yb) {
    const std::size_t n = ya.size();
    const std::size_t hop = static_cast<std::size_t>(size_ - 2 * radius_);
    const std::size_t padded = a.size();
    for (std::size_t start = 0; start < n; start += hop) {
      // Block inputs: padded samples [start, start + size); outputs [start, start + hop).
      const std::size_t avail = std::min<std::size_t>(size_, padded - start);
      for (std::size_t i = 0; i < avail; ++i) in_[i] = {a[start + i], b ? (*b)[start + i] : 0.0};
      std::fill(in_.begin() + static_cast<std::ptrdiff_t>(avail), in_.end(), 0.0);
      fft_.fwd(freq_, in_);
      std::complex<double>* f = freq_.data();
      const double* k = spectrum_.data();
      for (int i = 0; i < size_; ++i) f[i] *= k[i];
      fft_.inv(out_, freq_);
      const std::size_t count = std::min(hop, n - start);
      for (std::size_t i = 0; i < count; ++i) ya[start + i] = out_[radius_ + i].real();
      if (b)
        for (std::size_t i = 0; i < count; ++i) yb[start + i] = out_[radius_ + i].imag();
    }
  }

 private:
  int radius_;
  int size_ = 0;
  Eigen::FFT<double> fft_;
  std::vector<double> spectrum_;
  std::vector<std::complex<double>> in_, freq_, out_;
};

bool useDirect(const Kernel& kernel, ConvolutionMethod method) {
  return method == ConvolutionMethod::Direct ||
         (method == ConvolutionMethod::Auto && kernel.radius <= kDirectRadiusLimit);
}

void checkKernel(const Kernel& kernel) {
  if (kernel.taps.size() != 2 * static_cast<std::size_t>(kernel.radius) + 1)
    throw std::logic_error("kernel taps do not match its radius");
}

}  // namespace

void convolve(std::span<const double> x, const Kernel& kernel, Boundary boundary,
              std::span<double> y, ConvolutionMethod method) {
  checkKernel(kernel);
  if (y.size() != x.size()) throw std::logic_error("convolve: output size differs from input");
  if (x.empty()) return;
  std::vector<double> p;
  pad(x, kernel.radius, boundary, p);
  if (useDirect(kernel, method)) {
    direct(p, kernel, y);
  } else {
    FftConvolver fft(kernel, static_cast<int>(p.size()));
    fft.run(p, nullptr, y, {});
  }
}

Trajectories convolve(const Trajectories& in, const Kernel& kernel, Boundary boundary,
                      ConvolutionMethod method, int first, int count) {
  checkKernel(kernel);
  if (count < 0) count = in.frameCount() - first;
  if (first < 0 || count < 0 || first + count > in.frameCount())
    throw std::out_of_range("convolve: frame range outside the trajectories");
  Trajectories out = Trajectories::uninitialized(in.jointCount(), count);
  if (count == 0) return out;
  const int channels = 3 * in.jointCount();
  const auto& src = in.data();
  auto& dst = out.data();
  auto channel = [&](int c) {
    return std::span<const double>(src.col(c).data() + first, static_cast<std::size_t>(count));
  };
  auto output = [&](int c) {
    return std::span<double>(dst.col(c).data(), static_cast<std::size_t>(count));
  };
  std::vector<double> pa, pb;
  if (useDirect(kernel, method)) {
    for (int c = 0; c < channels; ++c) {
      pad(channel(c), kernel.radius, boundary, pa);
      direct(pa, kernel, output(c));
    }
    return out;
  }
  FftConvolver fft(kernel, count + 2 * kernel.radius);
  for (int c = 0; c < channels; c += 2) {
    pad(channel(c), kernel.radius, boundary, pa);
    const bool pair = c + 1 < channels;
    if (pair) pad(channel(c + 1), kernel.radius, boundary, pb);
    fft.run(pa, pair ? &pb : nullptr, output(c), pair ? output(c + 1) : std::span<double>());
  }
  return out;
}

}  // namespace trajex::core
