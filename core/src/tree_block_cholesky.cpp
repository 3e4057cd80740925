#include "tree_block_cholesky.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace trajex::core {

namespace {

// The inverse of the Cholesky factor L (L Lᵀ = a) of a 3×3 block, in closed form: Eigen's
// general triangular solve costs several times more at this size. False unless a is positive
// definite.
bool invertCholeskyFactor(const Eigen::Matrix3d& a, Eigen::Matrix3d& inverse) {
  const double d0 = a(0, 0);
  if (!(d0 > 0)) return false;
  const double i00 = 1 / std::sqrt(d0), l10 = a(1, 0) * i00, l20 = a(2, 0) * i00;
  const double d1 = a(1, 1) - l10 * l10;
  if (!(d1 > 0)) return false;
  const double i11 = 1 / std::sqrt(d1), l21 = (a(2, 1) - l20 * l10) * i11;
  const double d2 = a(2, 2) - l20 * l20 - l21 * l21;
  if (!(d2 > 0)) return false;
  const double i22 = 1 / std::sqrt(d2);
  const double i10 = -l10 * i00 * i11;
  inverse << i00, 0, 0, i10, i11, 0, -(l20 * i00 + l21 * i10) * i22, -l21 * i11 * i22, i22;
  return true;
}

}  // namespace

// The factor's and the solve's loops run on AVX2 where the processor has it, chosen when the
// program loads; without FMA (which AVX2 alone does not enable) both clones round alike, so the
// result does not depend on the machine.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define TRAJEX_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TRAJEX_AVX2_CLONES
#endif

TreeBlockCholesky::TreeBlockCholesky(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  first_.resize(n);
  depth_.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    first_[k] = static_cast<int>(ancestor_.size());
    for (int a = parent[k]; a >= 0; a = parent[a]) {
      ancestor_.push_back(a);
      ++depth_[k];
    }
  }
  // The deepest first: a node's descendants are all deeper than it.
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return depth_[a] > depth_[b]; });
  coupling_.assign(9 * ancestor_.size(), 0.0);
  factorCoupling_.resize(coupling_.size());
  inverseFactor_.resize(n);
}

TRAJEX_AVX2_CLONES bool TreeBlockCholesky::factor(const std::vector<Eigen::Matrix3d>& diagonal,
                                                  const Eigen::VectorXd& damping) {
  std::vector<Eigen::Matrix3d>& pivot = inverseFactor_;  // Schur complements, then C⁻¹
  for (int k = 0; k < nodeCount(); ++k) {
    pivot[k] = diagonal[k];
    pivot[k].diagonal() += damping.segment<3>(3 * k);
  }
  std::copy(coupling_.begin(), coupling_.end(), factorCoupling_.begin());
  for (int k : order_) {
    const Eigen::Matrix3d schur = pivot[k];
    if (!invertCholeskyFactor(schur, pivot[k])) return false;
    const int d = depth_[k];
    if (d == 0) continue;
    const int width = 3 * d;
    double* row = strip(factorCoupling_, k);
    // M_k· = C_k⁻¹ H_k·, row by row (C_k⁻¹ is lower triangular).
    const Eigen::Matrix3d& l = pivot[k];
    double *row0 = row, *row1 = row + width, *row2 = row + 2 * width;
    for (int e = 0; e < width; ++e) {
      const double x0 = row0[e], x1 = row1[e], x2 = row2[e];
      row0[e] = l(0, 0) * x0;
      row1[e] = l(1, 0) * x0 + l(1, 1) * x1;
      row2[e] = l(2, 0) * x0 + l(2, 1) * x1 + l(2, 2) * x2;
    }
    // Eliminating k updates the blocks among its ancestors: H_ij −= M_kiᵀ M_kj for ancestors
    // i = a_p, j = a_q (q ≥ p). The q-th ancestor of k is ancestor q − p − 1 of its p-th, so
    // a_p's strip takes M_{k,a_p}ᵀ times the tail of k's strip after block p.
    for (int p = 0; p < d; ++p) {
      const int i = ancestor_[first_[k] + p];
      const int tail = width - 3 * (p + 1);
      double* target = strip(factorCoupling_, i);
      // M_{k,a_p} as scalars (an Eigen 3×3 copy here was stored to the stack and re-read
      // across two stores: a store-forwarding stall per block), and the rest of k's strip
      // after it (distinct from a_p's strip).
      const double x[3][3] = {{row0[3 * p], row0[3 * p + 1], row0[3 * p + 2]},
                              {row1[3 * p], row1[3 * p + 1], row1[3 * p + 2]},
                              {row2[3 * p], row2[3 * p + 1], row2[3 * p + 2]}};
      Eigen::Matrix3d& pi = pivot[i];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          pi(a, b) -= x[0][a] * x[0][b] + x[1][a] * x[1][b] + x[2][a] * x[2][b];
      const double* __restrict r0 = row0 + 3 * (p + 1);
      const double* __restrict r1 = row1 + 3 * (p + 1);
      const double* __restrict r2 = row2 + 3 * (p + 1);
      for (int a = 0; a < 3; ++a) {
        const double c0 = x[0][a], c1 = x[1][a], c2 = x[2][a];
        double* __restrict out = target + a * tail;
        for (int e = 0; e < tail; ++e) out[e] -= c0 * r0[e] + c1 * r1[e] + c2 * r2[e];
      }
    }
  }
  return true;
}

TRAJEX_AVX2_CLONES void TreeBlockCholesky::solve(Eigen::VectorXd& b) const {
  // Mᵀy = b, descendants first: y_k = C_k⁻¹ (b_k − Σ_{d below k} M_dkᵀ y_d).
  for (int k : order_) {
    const Eigen::Vector3d y = inverseFactor_[k] * b.segment<3>(3 * k);
    b.segment<3>(3 * k) = y;
    const int d = depth_[k], width = 3 * d;
    const double* row = strip(factorCoupling_, k);
    for (int t = 0; t < d; ++t) {
      double* out = b.data() + 3 * ancestor_[first_[k] + t];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[c] -= row[r * width + 3 * t + c] * y[r];
    }
  }
  // Mx = y, ancestors first: x_k = C_k⁻ᵀ (y_k − Σ_a M_ka x_a).
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    const int k = *it;
    Eigen::Vector3d r = b.segment<3>(3 * k);
    const int d = depth_[k], width = 3 * d;
    const double* row = strip(factorCoupling_, k);
    for (int t = 0; t < d; ++t) {
      const double* x = b.data() + 3 * ancestor_[first_[k] + t];
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) r[a] -= row[a * width + 3 * t + c] * x[c];
    }
    b.segment<3>(3 * k) = inverseFactor_[k].transpose() * r;
  }
}

}  // namespace trajex::core
