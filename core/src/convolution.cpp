#include "trajex/core/convolution.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef TRAJEX_USE_FFTW
#include <fftw3.h>

#include <mutex>
#else
#include <unsupported/Eigen/FFT>
#endif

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

// FFTW's planner (called when a convolver makes its plans, and again when it destroys them) is
// not thread-safe unless told so, and batches filter several takes at once.
void makeFftPlanningThreadSafe() {
#ifdef TRAJEX_USE_FFTW
  static std::once_flag once;
  std::call_once(once, [] { fftw_make_planner_thread_safe(); });
#endif
}

// One block's forward and (unscaled) inverse transforms, in place on one buffer: a single
// buffer keeps a block's working set in cache at twice the size three buffers would allow.
#ifdef TRAJEX_USE_FFTW
class BlockTransform {
 public:
  explicit BlockTransform(int size) : data_(fftw_alloc_complex(static_cast<std::size_t>(size))) {
    if (!data_) throw std::bad_alloc();
    makeFftPlanningThreadSafe();
    // FFTW_ESTIMATE plans in microseconds; measured plans cost a tenth of a second per size,
    // more than a whole command takes.
    forward_ = fftw_plan_dft_1d(size, data_, data_, FFTW_FORWARD, FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_1d(size, data_, data_, FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  BlockTransform(const BlockTransform&) = delete;
  BlockTransform& operator=(const BlockTransform&) = delete;
  ~BlockTransform() {
    fftw_destroy_plan(forward_);
    fftw_destroy_plan(backward_);
    fftw_free(data_);
  }
  std::complex<double>* data() { return reinterpret_cast<std::complex<double>*>(data_); }
  void forward() { fftw_execute(forward_); }
  void inverse() { fftw_execute(backward_); }

 private:
  fftw_complex* data_;
  fftw_plan forward_ = nullptr, backward_ = nullptr;
};
#else
class BlockTransform {
 public:
  explicit BlockTransform(int size) : data_(size), scratch_(size) {
    fft_.SetFlag(Eigen::FFT<double>::Unscaled);
  }
  std::complex<double>* data() { return data_.data(); }
  void forward() { run(false); }
  void inverse() { run(true); }

 private:
  void run(bool inverse) {
    const auto n = static_cast<Eigen::Index>(data_.size());
    if (inverse)
      fft_.inv(scratch_.data(), data_.data(), n);
    else
      fft_.fwd(scratch_.data(), data_.data(), n);
    std::swap(data_, scratch_);
  }
  Eigen::FFT<double> fft_;
  std::vector<std::complex<double> > data_, scratch_;
};
#endif

// Overlap-save FFT convolution of one or two padded channels at once: two real signals ride in
// one complex transform (real and imaginary parts), since a symmetric kernel's spectrum is real.
// Each block of `size` inputs yields size − 2·radius outputs; see blockSize for the size.
class FftConvolver {
 public:
  FftConvolver(const Kernel& kernel, int paddedLength)
      : radius_(kernel.radius),
        size_(blockSize(kernel.radius, paddedLength)),
        transform_(size_),
        spectrum_(static_cast<std::size_t>(size_)) {
    std::complex<double>* k = transform_.data();
    std::fill(k, k + size_, 0.0);
    k[0] = kernel.at(0);
    for (int m = 1; m <= radius_; ++m) k[m] = k[size_ - m] = kernel.at(m);
    transform_.forward();
    // Symmetric kernel: a real spectrum; the inverse transform's 1/size folded in.
    for (int i = 0; i < size_; ++i) spectrum_[i] = k[i].real() / size_;
  }

  // The block size: the power of two of least transform time per output, t(N)·N / (N − 2·radius),
  // with t(N) the time per point of FFTW's estimated in-place plans, measured on these
  // machines for N = 2⁸ … 2¹⁵ (ns): flat to 2048, then the working set leaves the first caches
  // and a point costs up to four times as much. Never above the padded length's power of two.
  static int blockSize(int radius, int paddedLength) {
    static constexpr double kTimePerPoint[] = {1.48, 1.53, 1.80, 1.99, 2.84, 5.6, 5.9, 6.1};
    constexpr int kSmallest = 256;
    int whole = kSmallest;
    while (whole < paddedLength) whole *= 2;
    int best = 0;
    double bestTime = 0;
    int size = kSmallest;
    for (std::size_t i = 0; size <= whole; ++i, size *= 2) {
      if (size <= 2 * radius) continue;
      const double perPoint = kTimePerPoint[std::min(i, std::size(kTimePerPoint) - 1)];
      const double time = perPoint * size / (size - 2 * radius);
      if (best == 0 || time < bestTime) {
        best = size;
        bestTime = time;
      }
    }
    return best != 0 ? best : size;  // the first size longer than the kernel
  }

  // a (and b) are padded by radius on each side; ya (and yb) receive the unpadded outputs.
  void run(const std::vector<double>& a, const std::vector<double>* b, std::span<double> ya,
           std::span<double> yb) {
    const std::size_t n = ya.size();
    const std::size_t size = static_cast<std::size_t>(size_);
    const std::size_t hop = size - 2 * static_cast<std::size_t>(radius_);
    const std::size_t padded = a.size();
    std::complex<double>* c = transform_.data();
    const double* k = spectrum_.data();
    for (std::size_t start = 0; start < n; start += hop) {
      // Block inputs: padded samples [start, start + size); outputs [start, start + hop).
      const std::size_t avail = std::min(size, padded - start);
      if (b)
        for (std::size_t i = 0; i < avail; ++i) c[i] = {a[start + i], (*b)[start + i]};
      else
        for (std::size_t i = 0; i < avail; ++i) c[i] = {a[start + i], 0.0};
      std::fill(c + avail, c + size, 0.0);
      transform_.forward();
      for (std::size_t i = 0; i < size; ++i) c[i] *= k[i];
      transform_.inverse();
      const std::size_t count = std::min(hop, n - start);
      const std::complex<double>* out = c + radius_;
      for (std::size_t i = 0; i < count; ++i) ya[start + i] = out[i].real();
      if (b)
        for (std::size_t i = 0; i < count; ++i) yb[start + i] = out[i].imag();
    }
  }

 private:
  int radius_;
  int size_;
  BlockTransform transform_;
  std::vector<double> spectrum_;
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
