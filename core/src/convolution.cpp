#include "trajex/core/convolution.h"

#include <algorithm>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef TRAJEX_USE_FFTW
#define EIGEN_FFTW_DEFAULT
#endif
#include <unsupported/Eigen/FFT>

namespace trajex::core {

Boundary parseBoundary(std::string_view name) {
  if (name == "hold") return Boundary::Hold;
  if (name == "mirror") return Boundary::Mirror;
  if (name == "linear") return Boundary::Linear;
  if (name == "reflect") return Boundary::Reflect;
  throw std::invalid_argument("unknown boundary '" + std::string(name) +
                              "'; expected hold, mirror, linear or reflect");
}

const char* boundaryName(Boundary b) {
  switch (b) {
    case Boundary::Hold:
      return "hold";
    case Boundary::Mirror:
      return "mirror";
    case Boundary::Linear:
      return "linear";
    case Boundary::Reflect:
      return "reflect";
  }
  return "?";
}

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
  for (std::size_t i = 0; i < n; ++i) y[i] = k0 * base[i];
  // One pass per tap keeps the inner loop a vectorisable axpy over contiguous memory.
  for (int m = 1; m <= r; ++m) {
    const double km = kernel.at(m);
    const double* before = base - m;
    const double* after = base + m;
    for (std::size_t i = 0; i < n; ++i) y[i] += km * (before[i] + after[i]);
  }
}

// The smallest size >= n whose only prime factors are 2, 3 and 5 (fast for every FFT backend).
int smoothSize(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int v = m;
    for (int f : {2, 3, 5})
      while (v % f == 0) v /= f;
    if (v == 1) return m;
  }
}

// Convolves one or two padded channels at once: two real signals ride in one complex
// transform (real and imaginary parts), since the kernel's spectrum is real.
class FftConvolver {
 public:
  FftConvolver(const Kernel& kernel, int paddedLength) : size_(smoothSize(paddedLength)) {
    std::vector<std::complex<double>> k(size_, 0.0);
    k[0] = kernel.at(0);
    for (int m = 1; m <= kernel.radius; ++m) k[m] = k[size_ - m] = kernel.at(m);
    std::vector<std::complex<double>> spectrum;
    fft_.fwd(spectrum, k);
    spectrum_.resize(size_);
    for (int i = 0; i < size_; ++i) spectrum_[i] = spectrum[i].real();  // symmetric kernel
    in_.resize(size_);
  }

  void run(const std::vector<double>& a, const std::vector<double>* b, int r, std::span<double> ya,
           std::span<double> yb) {
    const std::size_t l = a.size();
    for (std::size_t i = 0; i < l; ++i) in_[i] = {a[i], b ? (*b)[i] : 0.0};
    std::fill(in_.begin() + static_cast<std::ptrdiff_t>(l), in_.end(), 0.0);
    fft_.fwd(freq_, in_);
    for (int i = 0; i < size_; ++i) freq_[i] *= spectrum_[i];
    fft_.inv(out_, freq_);
    for (std::size_t i = 0; i < ya.size(); ++i) ya[i] = out_[r + i].real();
    if (b)
      for (std::size_t i = 0; i < yb.size(); ++i) yb[i] = out_[r + i].imag();
  }

 private:
  int size_;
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
    throw std::invalid_argument("kernel taps do not match its radius");
}

}  // namespace

void convolve(std::span<const double> x, const Kernel& kernel, Boundary boundary,
              std::span<double> y, ConvolutionMethod method) {
  checkKernel(kernel);
  if (y.size() != x.size()) throw std::invalid_argument("convolve: output size differs from input");
  if (x.empty()) return;
  std::vector<double> p;
  pad(x, kernel.radius, boundary, p);
  if (useDirect(kernel, method)) {
    direct(p, kernel, y);
  } else {
    FftConvolver fft(kernel, static_cast<int>(p.size()));
    fft.run(p, nullptr, kernel.radius, y, {});
  }
}

Trajectories convolve(const Trajectories& in, const Kernel& kernel, Boundary boundary,
                      ConvolutionMethod method, int first, int count) {
  checkKernel(kernel);
  if (count < 0) count = in.frameCount() - first;
  if (first < 0 || count < 0 || first + count > in.frameCount())
    throw std::out_of_range("convolve: frame range outside the trajectories");
  Trajectories out(in.jointCount(), count);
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
    fft.run(pa, pair ? &pb : nullptr, kernel.radius, output(c),
            pair ? output(c + 1) : std::span<double>());
  }
  return out;
}

}  // namespace trajex::core
