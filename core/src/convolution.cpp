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

// One block's forward and (unscaled) inverse transforms, in place on one buffer: a single
// buffer keeps a block's working set in cache at twice the size three buffers would allow.
// Complex blocks carry two real channels (real and imaginary parts); real blocks one channel,
// as size / 2 + 1 complex bins (FFTW's r2c / c2r, whose inner transform is half as long).
#ifdef TRAJEX_USE_FFTW
// FFTW's planner (called when a convolver makes its plans, and again when it destroys them) is
// not thread-safe unless told so, and batches filter several takes at once.
void makeFftPlanningThreadSafe() {
  static std::once_flag once;
  std::call_once(once, [] { fftw_make_planner_thread_safe(); });
}

constexpr bool kRealBlocks = true;
class BlockTransform {
 public:
  BlockTransform(int size, bool real)
      : real_(real),
        data_(fftw_alloc_complex(static_cast<std::size_t>(real ? size / 2 + 1 : size))) {
    if (!data_) throw std::bad_alloc();
    makeFftPlanningThreadSafe();
    // FFTW_ESTIMATE plans in microseconds; measured plans cost a tenth of a second per size,
    // more than a whole command takes.
    if (real) {
      double* r = reinterpret_cast<double*>(data_);
      forward_ = fftw_plan_dft_r2c_1d(size, r, data_, FFTW_ESTIMATE);
      backward_ = fftw_plan_dft_c2r_1d(size, data_, r, FFTW_ESTIMATE);
    } else {
      forward_ = fftw_plan_dft_1d(size, data_, data_, FFTW_FORWARD, FFTW_ESTIMATE);
      backward_ = fftw_plan_dft_1d(size, data_, data_, FFTW_BACKWARD, FFTW_ESTIMATE);
    }
  }
  BlockTransform(const BlockTransform&) = delete;
  BlockTransform& operator=(const BlockTransform&) = delete;
  ~BlockTransform() {
    fftw_destroy_plan(forward_);
    fftw_destroy_plan(backward_);
    fftw_free(data_);
  }
  // Complex blocks: the samples in, the spectrum, the result out. Real blocks: samples() in
  // and out, spectrum() between.
  std::complex<double>* data() { return reinterpret_cast<std::complex<double>*>(data_); }
  double* samples() { return reinterpret_cast<double*>(data_); }
  void forward() { fftw_execute(forward_); }
  void inverse() { fftw_execute(backward_); }
  bool real() const { return real_; }

 private:
  bool real_;
  fftw_complex* data_;
  fftw_plan forward_ = nullptr, backward_ = nullptr;
};
#else
constexpr bool kRealBlocks = false;
class BlockTransform {
 public:
  BlockTransform(int size, bool /*real: FFTW only*/) : data_(size), scratch_(size) {
    fft_.SetFlag(Eigen::FFT<double>::Unscaled);
  }
  std::complex<double>* data() { return data_.data(); }
  double* samples() { return nullptr; }
  void forward() { run(false); }
  void inverse() { run(true); }
  bool real() const { return false; }

 private:
  // Eigen's transforms are out of place; the result is copied back, so that data() stays the
  // one buffer a convolver holds on to across transforms (swapping the two would move it).
  void run(bool inverse) {
    const auto n = static_cast<Eigen::Index>(data_.size());
    if (inverse)
      fft_.inv(scratch_.data(), data_.data(), n);
    else
      fft_.fwd(scratch_.data(), data_.data(), n);
    std::copy(scratch_.begin(), scratch_.end(), data_.begin());
  }
  Eigen::FFT<double> fft_;
  std::vector<std::complex<double> > data_, scratch_;
};
#endif

// The block: its size and whether it is real (one channel) or complex (two).
struct BlockChoice {
  int size = 0;
  bool real = false;
};

// The block of least transform time per output sample, t(N)·N / (N − 2·radius), with t(N) the
// time per sample of a forward and inverse transform of FFTW's estimated in-place plans,
// measured on these machines for N = 2⁸ … 2¹⁵ (ns): complex blocks are the faster up to
// 2048-4096, then their working set leaves the first caches and a sample costs three times as
// much, while real blocks stay near 3 ns up to 16,384 — so wide kernels take long real blocks
// and lose little to the overlap. Never above the padded length's power of two.
BlockChoice chooseBlock(int radius, int paddedLength) {
  static constexpr double kComplexTime[] = {1.5, 1.6, 1.99, 2.18, 2.96, 6.0, 6.3, 6.5};
  static constexpr double kRealTime[] = {2.8, 2.8, 2.72, 2.65, 2.78, 3.04, 3.22, 4.71};
  constexpr int kSmallest = 256;
  int whole = kSmallest;
  while (whole < paddedLength) whole *= 2;
  BlockChoice best;
  double bestTime = 0;
  int size = kSmallest;
  for (std::size_t i = 0; size <= whole; ++i, size *= 2) {
    if (size <= 2 * radius) continue;
    const std::size_t row = std::min(i, std::size(kComplexTime) - 1);
    const double overlap = static_cast<double>(size) / (size - 2 * radius);
    for (bool real : {false, true}) {
      if (real && !kRealBlocks) continue;
      const double time = (real ? kRealTime[row] : kComplexTime[row]) * overlap;
      if (best.size == 0 || time < bestTime) {
        best = {size, real};
        bestTime = time;
      }
    }
  }
  if (best.size == 0) best.size = size;  // the first size longer than the kernel
  return best;
}

// Overlap-save FFT convolution of padded channels, one or two a block (see chooseBlock). The
// kernel is symmetric, so its spectrum is real, and two real channels can ride in one complex
// transform. Each block of `size` inputs yields size − 2·radius outputs.
class FftConvolver {
 public:
  FftConvolver(const Kernel& kernel, int paddedLength)
      : FftConvolver(kernel, chooseBlock(kernel.radius, paddedLength)) {}

  // a (and b) are padded by radius on each side; ya (and yb) receive the unpadded outputs.
  void run(const std::vector<double>& a, const std::vector<double>* b, std::span<double> ya,
           std::span<double> yb) {
    if (!transform_.real()) return runComplex(a, b, ya, yb);
    runReal(a, ya);
    if (b) runReal(*b, yb);
  }

 private:
  FftConvolver(const Kernel& kernel, BlockChoice block)
      : radius_(kernel.radius), size_(block.size), transform_(block.size, block.real) {
    const std::size_t size = static_cast<std::size_t>(size_);
    // The kernel, centred on sample 0 and wrapped around.
    std::vector<double> wrapped(size, 0.0);
    wrapped[0] = kernel.at(0);
    for (int m = 1; m <= radius_; ++m) wrapped[m] = wrapped[size - m] = kernel.at(m);
    const std::complex<double>* bins = transform_.data();
    if (transform_.real()) {
      std::copy(wrapped.begin(), wrapped.end(), transform_.samples());
      spectrum_.resize(size / 2 + 1);
    } else {
      std::copy(wrapped.begin(), wrapped.end(), transform_.data());
      spectrum_.resize(size);
    }
    transform_.forward();
    // A real spectrum; the inverse transform's 1/size folded in.
    for (std::size_t i = 0; i < spectrum_.size(); ++i) spectrum_[i] = bins[i].real() / size_;
  }

  void runComplex(const std::vector<double>& a, const std::vector<double>* b, std::span<double> ya,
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

  void runReal(const std::vector<double>& a, std::span<double> ya) {
    const std::size_t n = ya.size();
    const std::size_t size = static_cast<std::size_t>(size_);
    const std::size_t hop = size - 2 * static_cast<std::size_t>(radius_);
    const std::size_t padded = a.size();
    double* x = transform_.samples();
    std::complex<double>* c = transform_.data();
    const double* k = spectrum_.data();
    for (std::size_t start = 0; start < n; start += hop) {
      const std::size_t avail = std::min(size, padded - start);
      std::copy(a.begin() + static_cast<std::ptrdiff_t>(start),
                a.begin() + static_cast<std::ptrdiff_t>(start + avail), x);
      std::fill(x + avail, x + size, 0.0);
      transform_.forward();
      for (std::size_t i = 0; i < spectrum_.size(); ++i) c[i] *= k[i];
      transform_.inverse();
      const std::size_t count = std::min(hop, n - start);
      std::copy(x + radius_, x + radius_ + count, ya.begin() + static_cast<std::ptrdiff_t>(start));
    }
  }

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
