#pragma once

// Cholesky factorisation of a symmetric positive definite matrix of 3×3 blocks whose nonzero
// blocks couple a node only with itself and its ancestors in a tree (the normal equations of a
// kinematic tree: a joint's target moves with the joints above it). Eliminating every node before
// its ancestors creates no fill-in (the nodes a node couples with are its ancestors, which already
// couple with each other), so the factor has the matrix's own pattern and costs Σ depth² block
// products instead of the cube of the unknowns.
//
// The matrix is H = MᵀM with M block lower triangular in any order that puts ancestors first:
// M_kk = C_kᵀ (C_k C_kᵀ the node's Schur-complemented diagonal block) and M_ka = C_k⁻¹ H_ka for
// each ancestor a. A node's blocks towards its ancestors are stored as one 3 × 3·depth row-major
// strip, nearest ancestor first: eliminating a node subtracts a 3×3 multiple of the tail of its
// strip from each ancestor's whole strip, in contiguous runs the compiler vectorises.

#include <Eigen/Core>
#include <vector>

namespace trajex::core {

class TreeBlockCholesky {
 public:
  TreeBlockCholesky() = default;
  // parent[node]: the node's parent in the tree, or -1 at a root; any node order.
  explicit TreeBlockCholesky(const std::vector<int>& parent);

  int nodeCount() const { return static_cast<int>(first_.size()); }
  int depth(int node) const { return depth_[node]; }
  // The t-th ancestor of a node, nearest (its parent) first.
  int ancestor(int node, int t) const { return ancestor_[first_[node] + t]; }
  using Block = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>, 0, Eigen::OuterStride<>>;
  using ConstBlock =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>, 0, Eigen::OuterStride<>>;
  // The block of H in the node's block row and its t-th ancestor's block column.
  Block coupling(int node, int t) {
    return Block(strip(coupling_, node) + 3 * t, Eigen::OuterStride<>(3 * depth_[node]));
  }
  ConstBlock coupling(int node, int t) const {
    return ConstBlock(strip(coupling_, node) + 3 * t, Eigen::OuterStride<>(3 * depth_[node]));
  }

  // Factorises H: the given diagonal blocks plus `damping` (one value per unknown, node-major)
  // on the diagonal, and the couplings set above. False if H is not positive definite.
  bool factor(const std::vector<Eigen::Matrix3d>& diagonal, const Eigen::VectorXd& damping);
  // x = H⁻¹·b in place, with the last factor.
  void solve(Eigen::VectorXd& b) const;

 private:
  // A node's strip of 3 × 3·depth values in `blocks` (coupling_ or factorCoupling_).
  double* strip(std::vector<double>& blocks, int node) { return blocks.data() + 9 * first_[node]; }
  const double* strip(const std::vector<double>& blocks, int node) const {
    return blocks.data() + 9 * first_[node];
  }

  std::vector<int> first_;     // per node: its first entry in ancestor_ (and strip, ×9)
  std::vector<int> depth_;     // per node: how many ancestors it has
  std::vector<int> ancestor_;  // per node, nearest first
  std::vector<int> order_;     // every node after its descendants
  std::vector<double> coupling_;
  // The factor: C_k⁻¹ per node and the strips of M_ka.
  std::vector<Eigen::Matrix3d> inverseFactor_;
  std::vector<double> factorCoupling_;
};

}  // namespace trajex::core
