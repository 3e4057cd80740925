#include "trajex/core/ik.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "trajex/core/bvh_layout.h"
#include "trajex/core/easing.h"
#include "trajex/core/error.h"
#include "trajex/core/joint_names.h"
#include "trajex/core/kinematics.h"
#include "tree_block_cholesky.h"

namespace trajex::core {

namespace {

Eigen::Matrix3d cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Quaterniond expMap(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12)
    return Eigen::Quaterniond(1, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  const double k = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), k * w.x(), k * w.y(), k * w.z());
}

// Inverse of the left Jacobian of SO(3): log(exp(δ)·exp(φ)) ≈ φ + J_l⁻¹(φ)·δ for small δ.
Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d k = cross(phi);
  const double c =
      theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                   : 1.0 / (theta * theta) - (1 + std::cos(theta)) / (2 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * k + c * k * k;
}

Eigen::Vector3d logMap(const Eigen::Quaterniond& q0) {
  const double sign = q0.w() < 0 ? -1.0 : 1.0;
  const Eigen::Vector3d v = sign * q0.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return v * (2.0 * std::atan2(s, sign * q0.w()) / s);
}

constexpr double kPolishedStep = 1e-5;  // radians
// The polish stops after a step that lowered the cost by less than this share of what is left:
// the targets are then out of the bones' reach, the residual is theirs, and a further step
// would move joints by a fraction of a millimetre (reachable targets lose most of their cost
// per step, so they are still met to rounding).
constexpr double kPolishGain = 0.01;

// Everything about the skeleton the solver reuses on every frame.
struct Model {
  const Skeleton* skeleton = nullptr;
  int joints = 0;
  std::vector<int> parent;
  std::vector<int> active;        // per joint: index of its rotation unknown, or -1
  std::vector<int> activeJoints;  // joint of each rotation unknown
  std::vector<int> roots;         // joints whose translation is solved
  std::vector<int> rootOf;        // per joint: its root
  std::vector<int> rootSlot;      // per joint: first unknown of its root's translation, or -1
  int unknowns = 0;
  double scale = 1;   // mean bone length
  bool dense = true;  // normal equations and Cholesky; else matrix-free conjugate gradients
  // The tree of the unknowns' 3-blocks (a rotation's parent is the nearest rotation above it, the
  // top one's its root's translation) that the Cholesky factorises along (dense solves).
  TreeBlockCholesky tree;
};

Model buildModel(const Skeleton& s, IkLinearSolver solver = IkLinearSolver::Dense) {
  Model m;
  m.skeleton = &s;
  m.joints = s.jointCount();
  m.parent.assign(s.parents().begin(), s.parents().end());
  std::vector<char> hasDescendant(m.joints, 0);
  for (int j = m.joints - 1; j >= 0; --j)
    if (m.parent[j] >= 0) hasDescendant[m.parent[j]] = 1;
  m.active.assign(m.joints, -1);
  m.rootOf.assign(m.joints, 0);
  int next = 0;
  for (int j = 0; j < m.joints; ++j) {
    if (m.parent[j] < 0) {
      m.rootOf[j] = j;
      m.roots.push_back(j);
    } else {
      m.rootOf[j] = m.rootOf[m.parent[j]];
    }
    // A leaf's rotation moves no joint; a joint without rotation channels cannot turn.
    if (hasDescendant[j] && s.rotationChannelCount(j) == 3) {
      m.active[j] = next++;
      m.activeJoints.push_back(j);
    }
  }
  m.unknowns = 3 * static_cast<int>(m.roots.size()) + 3 * next;
  m.rootSlot.assign(m.joints, -1);
  std::vector<int> rootIndex(m.joints, -1);
  for (std::size_t r = 0; r < m.roots.size(); ++r) rootIndex[m.roots[r]] = static_cast<int>(r);
  for (int j = 0; j < m.joints; ++j) {
    const int root = m.rootOf[j];
    if (!s.hasAnimatedTranslation(root)) continue;
    m.rootSlot[j] = 3 * next + 3 * rootIndex[root];
  }
  m.dense = solver == IkLinearSolver::Dense ||
            (solver == IkLinearSolver::Auto && m.unknowns <= kDenseIkUnknowns);
  // The factor's blocks cost unknowns × depth; only the dense solves keep them.
  if (m.dense) {
    std::vector<int> nodeParent(m.unknowns / 3, -1);
    for (int j : m.activeJoints) {
      int a = m.parent[j];
      while (a >= 0 && m.active[a] < 0) a = m.parent[a];
      nodeParent[m.active[j]] = a >= 0 ? m.active[a] : m.rootSlot[j] >= 0 ? m.rootSlot[j] / 3 : -1;
    }
    m.tree = TreeBlockCholesky(nodeParent);
  }
  double total = 0;
  int bones = 0;
  for (int j = 0; j < m.joints; ++j) {
    if (m.parent[j] >= 0) {
      total += s.joint(j).offset.norm();
      ++bones;
    }
  }
  m.scale = bones && total > 0 ? total / bones : 1.0;
  return m;
}

// One frame's pose and its world transforms.
struct Pose {
  std::vector<Eigen::Quaterniond> local;
  std::vector<Eigen::Vector3d> translation;
  std::vector<Eigen::Quaterniond> world;
  std::vector<Eigen::Vector3d> position;
  // Per joint: log(local · reference⁻¹), the pull's residual, as the cost last found it.
  std::vector<Eigen::Vector3d> poseResidual;

  void forward(const Model& m) {
    for (int j = 0; j < m.joints; ++j) {
      const int p = m.parent[j];
      if (p < 0) {
        world[j] = local[j];
        position[j] = translation[j];
      } else {
        world[j] = world[p] * local[j];
        position[j] = position[p] + world[p] * translation[j];
      }
    }
  }
};

// Projects joint j's rotation onto what the original skeleton's channels and limits allow.
struct LimitProjector {
  const Skeleton* original = nullptr;
  bool enabled = false;

  void apply(int j, Eigen::Quaterniond& q) const {
    if (!enabled) return;
    const Joint& joint = original->joint(j);
    const auto& slots = original->rotationChannels(j);
    const EulerOrder& order = original->rotationOrder(j);
    const Eigen::Quaterniond inFrame = joint.axis.conjugate() * q * joint.axis;
    Eigen::Vector3d e = quaternionToEuler(inFrame, order);
    bool changed = false;
    for (int m = 0; m < 3; ++m) {
      if (slots[m] < 0) {
        changed |= e[m] != 0;
        e[m] = 0;  // no dof about this axis
        continue;
      }
      if (joint.limits.empty()) continue;
      const ChannelLimit& lim = joint.limits[slots[m]];
      const double raw = original->angleUnit() == AngleUnit::Degrees ? radToDeg(e[m]) : e[m];
      const double clamped = std::clamp(raw, lim.lo, lim.hi);
      if (clamped != raw) {
        e[m] = original->angleUnit() == AngleUnit::Degrees ? degToRad(clamped) : clamped;
        changed = true;
      }
    }
    if (changed) q = joint.axis * eulerToQuaternion(e, order) * joint.axis.conjugate();
  }
};

struct FrameTargets {
  const Eigen::Vector3d* point;  // per joint
  const double* weight;          // per joint
};

class FrameSolver {
 public:
  FrameSolver(const Model& m, const IkOptions& options, const LimitProjector& limits)
      : m_(m),
        options_(options),
        limits_(limits),
        tree_(m.tree),
        g_(m.unknowns),
        step_(m.unknowns),
        damping_(m.unknowns) {
    const std::size_t blocks = static_cast<std::size_t>(m.unknowns / 3);
    block_.resize(blocks);
    poseBlock_.assign(blocks, Eigen::Matrix3d::Zero());
    relative_.resize(m.joints);
    sum_.resize(m.joints);
    moment_.resize(m.joints);
    subtreeWeight_.resize(m.joints);
    subtreeFirstMoment_.resize(m.joints);
    subtreeSecondMoment_.resize(m.joints);
    if (!m.dense) {
      preconditioner_.resize(blocks);
      residual_.resize(m.unknowns);
      direction_.resize(m.unknowns);
      product_.resize(m.unknowns);
      scaled_.resize(m.unknowns);
      spin_.resize(m.joints);
      lever_.resize(m.joints);
    }
    pose_.local.resize(m.joints);
    pose_.translation.resize(m.joints);
    pose_.world.resize(m.joints);
    pose_.position.resize(m.joints);
    pose_.poseResidual.resize(m.joints);
    trial_ = pose_;
  }

  Pose& pose() { return pose_; }

  // The Gauss-Newton system at pose(), for tests (see ik_detail::normalEquations).
  void linearise(const FrameTargets& targets, const std::vector<Eigen::Quaterniond>& reference,
                 double poseWeight, Eigen::MatrixXd& h, Eigen::VectorXd& g) {
    pose_.forward(m_);
    costOf(pose_, targets, reference, poseWeight);
    assemble(targets, poseWeight);
    g = g_;
    if (m_.dense) {
      h = blockDiagonal();
      for (int k = 0; k < tree_.nodeCount(); ++k)
        for (int t = 0; t < tree_.depth(k); ++t) {
          const Eigen::Index row = 3 * k, column = 3 * tree_.ancestor(k, t);
          h.block<3, 3>(row, column) = tree_.coupling(k, t);
          h.block<3, 3>(column, row) = tree_.coupling(k, t).transpose();
        }
      return;
    }
    // Column by column from the matrix-free product.
    h.resize(m_.unknowns, m_.unknowns);
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(m_.unknowns), column(m_.unknowns);
    for (int i = 0; i < m_.unknowns; ++i) {
      unit[i] = 1;
      multiply(targets, unit, column);
      h.col(i) = column;
      unit[i] = 0;
    }
  }

  // The 3×3 diagonal blocks the iterative solve preconditions with (after linearise).
  Eigen::MatrixXd blockDiagonal() const {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m_.unknowns, m_.unknowns);
    for (std::size_t b = 0; b < block_.size(); ++b)
      d.block<3, 3>(static_cast<Eigen::Index>(3 * b), static_cast<Eigen::Index>(3 * b)) = block_[b];
    return d;
  }

  void step(const Eigen::VectorXd& delta) {
    pose_.forward(m_);
    Pose next = pose_;
    applyStep(next, delta);
    pose_ = std::move(next);
  }

  // Solves in place from pose() as the start; returns the iterations used. The pull towards
  // the reference first settles the directions positions leave free (twists, near-straight
  // limbs).
  // `budgetScale` multiplies the iteration budget (frames solved again because a foot moved too
  // fast there: a leg pulled past its reach converges slowly, and stopping early makes it jitter).
  int solve(const FrameTargets& targets, const std::vector<Eigen::Quaterniond>& reference,
            bool coldStart, int budgetScale = 1, bool polish = true) {
    const double poseWeight = options_.poseWeight * m_.scale * m_.scale;
    // A cold start (the first frame of a chunk) is far from the solution; later frames start
    // next to it. A larger budget for the first frame keeps the next ones from jumping.
    const int budget = budgetScale * (coldStart ? 25 : 1) * options_.maxIterations;
    // Targets that bones of fixed length cannot meet leave a residual that Gauss–Newton
    // approaches only linearly; once a step turns no joint by more than options_.settledStep,
    // what is left moves joints by millimetres at most, and the polish follows.
    int used = minimise(targets, reference, poseWeight, budget, 0.0, 1e-3, options_.settledStep);
    // Polish: Gauss-Newton on the positions alone, with a tiny Tikhonov term on the step so that
    // directions the positions do not see stay where the pull put them. Reachable targets are
    // then met to rounding (it converges quadratically there, so a step under kPolishedStep
    // leaves an error of its square); unreachable ones move only a little, so their polish
    // ends after a step that gained under kPolishGain of the cost (a second step there took a
    // third of the solve's time).
    if (polish)
      used += minimise(targets, reference, 0.0, 2, 1e-8 * m_.scale * m_.scale, 1e-8, kPolishedStep,
                       kPolishGain);
    return used;
  }

 private:
  int minimise(const FrameTargets& targets, const std::vector<Eigen::Quaterniond>& reference,
               double poseWeight, int maxIterations, double stepRegularisation,
               double initialDamping, double settledStep, double leastGain = 0) {
    const double tolerance = options_.tolerance * std::max(1.0, m_.scale);
    pose_.forward(m_);
    double cost = costOf(pose_, targets, reference, poseWeight);
    double lambda = initialDamping;
    int iterations = 0;
    while (iterations < maxIterations) {
      ++iterations;
      assemble(targets, poseWeight);
      bool improved = false, gainedLittle = false;
      for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
        const bool solved = m_.dense
                                ? solveDense(lambda, poseWeight, stepRegularisation)
                                : solveIterative(targets, lambda, poseWeight, stepRegularisation);
        if (!solved) {
          lambda *= 10;
          continue;
        }
        trial_ = pose_;
        applyStep(trial_, step_);
        trial_.forward(m_);
        const double trialCost = costOf(trial_, targets, reference, poseWeight);
        if (trialCost <= cost) {
          std::swap(pose_, trial_);
          gainedLittle = cost - trialCost < leastGain * trialCost;
          cost = trialCost;
          lambda = std::max(lambda * 0.3, 1e-10);
          improved = true;
        } else {
          lambda *= 10;
        }
      }
      // Converged: no step helps, or the step is tiny, or it turned no joint by more than
      // settledStep radians (and moved no root by more than that share of a bone), or it
      // lowered the cost by less than leastGain of what is left.
      if (!improved || gainedLittle || step_.norm() < tolerance || largestMove() < settledStep)
        break;
    }
    return iterations;
  }

  // The largest rotation of the last step (radians) or move of a root over the mean bone.
  double largestMove() const {
    const int rotations = 3 * static_cast<int>(m_.activeJoints.size());
    double largest = 0;
    for (int b = 0; b < m_.unknowns / 3; ++b) {
      const double n = step_.segment<3>(3 * b).norm();
      largest = std::max(largest, 3 * b < rotations ? n : n / m_.scale);
    }
    return largest;
  }

  // Damping of unknown i: λ·(H_ii + pose weight) plus the Tikhonov term; unknowns nothing
  // constrains get a unit diagonal so they stay put.
  static double damping(double hii, double lambda, double poseWeight, double regularisation) {
    return (hii == 0 ? 1.0 : 0.0) + lambda * (hii + poseWeight + 1e-12) + regularisation;
  }

  void setDamping(double lambda, double poseWeight, double regularisation) {
    for (std::size_t b = 0; b < block_.size(); ++b)
      for (int i = 0; i < 3; ++i)
        damping_[static_cast<Eigen::Index>(3 * b) + i] =
            damping(block_[b](i, i), lambda, poseWeight, regularisation);
  }

  // Cholesky along the tree of the unknowns: no fill-in, Σ depth² block products.
  bool solveDense(double lambda, double poseWeight, double regularisation) {
    setDamping(lambda, poseWeight, regularisation);
    if (!tree_.factor(block_, damping_)) return false;
    step_ = -g_;
    tree_.solve(step_);
    return step_.allFinite();
  }

  // Preconditioned conjugate gradients on (JᵀWJ + pose term + damping)·Δ = −g, never forming
  // the matrix. The cap on iterations bounds the work; Levenberg–Marquardt only needs a descent
  // step, and every iterate of CG from zero is one.
  bool solveIterative(const FrameTargets& t, double lambda, double poseWeight,
                      double regularisation) {
    constexpr int kMaxIterations = 60;
    setDamping(lambda, poseWeight, regularisation);
    for (std::size_t b = 0; b < block_.size(); ++b) {
      Eigen::Matrix3d p = block_[b];
      p.diagonal() += damping_.segment<3>(static_cast<Eigen::Index>(3 * b));
      const Eigen::LLT<Eigen::Matrix3d> llt(p);
      if (llt.info() != Eigen::Success) return false;
      preconditioner_[b] = llt.solve(Eigen::Matrix3d::Identity());
    }
    auto precondition = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
      for (std::size_t b = 0; b < block_.size(); ++b) {
        const Eigen::Index i = static_cast<Eigen::Index>(3 * b);
        z.segment<3>(i) = preconditioner_[b] * r.segment<3>(i);
      }
    };
    step_.setZero();
    residual_ = -g_;
    precondition(residual_, scaled_);
    direction_ = scaled_;
    double rz = residual_.dot(scaled_);
    const double stop = 1e-20 * g_.squaredNorm();
    for (int it = 0; it < kMaxIterations && residual_.squaredNorm() > stop; ++it) {
      multiply(t, direction_, product_);
      product_ += damping_.cwiseProduct(direction_);
      const double curvature = direction_.dot(product_);
      if (!(curvature > 0)) break;
      const double alpha = rz / curvature;
      step_ += alpha * direction_;
      residual_ -= alpha * product_;
      precondition(residual_, scaled_);
      const double next = residual_.dot(scaled_);
      direction_ = scaled_ + (next / rz) * direction_;
      rz = next;
    }
    return step_.allFinite();
  }

  // y = JᵀWJ·x plus the pose term, in two passes over the tree. Down: the velocity of joint k
  // for rates x is v_k = Σ_a ω_a × (p_k − p_a) + t = s_k × p_k − l_k + t, with the rotation
  // rates s_k = Σ ω_a and the levers l_k = Σ ω_a × p_a of its ancestors a summed from the
  // parent's. Up: u_k = w_k·v_k, and y_j = Σ_{k below j} (p_k − p_j) × u_k = Σ p_k × u_k −
  // p_j × Σ u_k, with both sums gathered from the children.
  void multiply(const FrameTargets& t, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    for (int k = 0; k < m_.joints; ++k) {
      const int p = m_.parent[k];
      if (p < 0) {
        spin_[k].setZero();
        lever_[k].setZero();
      } else {
        spin_[k] = spin_[p];
        lever_[k] = lever_[p];
        if (m_.active[p] >= 0) {
          const Eigen::Vector3d w = x.segment<3>(3 * m_.active[p]);
          spin_[k] += w;
          lever_[k] += w.cross(relative_[p]);
        }
      }
      Eigen::Vector3d v = spin_[k].cross(relative_[k]) - lever_[k];
      if (m_.rootSlot[k] >= 0) v += x.segment<3>(m_.rootSlot[k]);
      sum_[k] = t.weight[k] > 0 ? Eigen::Vector3d(t.weight[k] * v) : Eigen::Vector3d::Zero();
    }
    gather(y);
    for (int j : m_.activeJoints) {
      const int i = 3 * m_.active[j];
      y.segment<3>(i) += poseBlock_[m_.active[j]] * x.segment<3>(i);
    }
  }

  // From per-joint vectors u_k in sum_: y_j = Σ_{k below j} (p_k − p_j) × u_k for the rotation
  // unknowns and Σ u_k over a root's joints for its translation.
  void gather(Eigen::VectorXd& y) {
    for (int k = 0; k < m_.joints; ++k) moment_[k] = relative_[k].cross(sum_[k]);
    for (int k = m_.joints - 1; k >= 0; --k) {
      const int p = m_.parent[k];
      if (p < 0) continue;
      sum_[p] += sum_[k];
      moment_[p] += moment_[k];
    }
    y.setZero();
    for (int j : m_.activeJoints)
      y.segment<3>(3 * m_.active[j]) = moment_[j] - relative_[j].cross(sum_[j]);
    for (int r : m_.roots)
      if (m_.rootSlot[r] >= 0) y.segment<3>(m_.rootSlot[r]) = sum_[r];
  }

  // Normal equations H·Δ = −g of the linearised cost, from subtree sums of w, w·p and w·p pᵀ
  // (positions relative to the first root so the sums do not cancel): the gradient and the 3×3
  // diagonal blocks H_jj = Σ_{k below j} w_k (|d|² I − d dᵀ), d = p_k − p_j, for both solves, and
  // for the dense one the blocks between a rotation and each unknown above it,
  //   H_ja = Σ_{k below j} w_k ((d_a·d_j) I − d_a d_jᵀ), d_a = p_k − p_a (a rotation),
  //   H_jt = [Σ_{k below j} w_k d_j]×                                 (a root's translation),
  // each from the sums over j's subtree in a few 3×3 products.
  void assemble(const FrameTargets& t, double poseWeight) {
    const Eigen::Vector3d origin = pose_.position[m_.roots.front()];
    for (int k = 0; k < m_.joints; ++k) {
      relative_[k] = pose_.position[k] - origin;
      const double w = t.weight[k] > 0 ? t.weight[k] : 0.0;
      sum_[k] = w * (pose_.position[k] - t.point[k]);
    }
    gather(g_);
    for (int k = 0; k < m_.joints; ++k) {
      const double w = t.weight[k] > 0 ? t.weight[k] : 0.0;
      subtreeWeight_[k] = w;
      subtreeFirstMoment_[k] = w * relative_[k];
      subtreeSecondMoment_[k] = w * relative_[k] * relative_[k].transpose();
    }
    for (int k = m_.joints - 1; k >= 0; --k) {
      const int p = m_.parent[k];
      if (p < 0) continue;
      subtreeWeight_[p] += subtreeWeight_[k];
      subtreeFirstMoment_[p] += subtreeFirstMoment_[k];
      subtreeSecondMoment_[p] += subtreeSecondMoment_[k];
    }
    for (auto& b : block_) b.setZero();
    for (int j : m_.activeJoints) {
      const Eigen::Vector3d& q = relative_[j];
      const Eigen::Vector3d& s1 = subtreeFirstMoment_[j];
      const Eigen::Matrix3d m = subtreeSecondMoment_[j] - s1 * q.transpose() - q * s1.transpose() +
                                subtreeWeight_[j] * q * q.transpose();
      block_[m_.active[j]] = m.trace() * Eigen::Matrix3d::Identity() - m;
    }
    if (m_.dense) assembleCouplings();
    const std::size_t rootBase = m_.activeJoints.size();
    for (std::size_t r = 0; r < m_.roots.size(); ++r)
      if (m_.rootSlot[m_.roots[r]] >= 0)
        block_[rootBase + r] = subtreeWeight_[m_.roots[r]] * Eigen::Matrix3d::Identity();
    // The polish has no pull: nothing to add (and no residuals were computed for it).
    if (poseWeight == 0) {
      for (auto& b : poseBlock_) b.setZero();
      return;
    }
    addPoseTerm(poseWeight, [&](int ia, const Eigen::Matrix3d& h) {
      poseBlock_[ia / 3] = h;
      block_[ia / 3] += h;
    });
  }

  // The pull towards the reference pose: residual φ_j = log(Q_j·ref⁻¹), as the last costOf of
  // the pose left it; the update Q_j ← exp(W_pᵀω)·Q_j moves it by A·ω with A = J_l⁻¹(φ_j)·W_pᵀ.
  // Adds Aᵀφ to the gradient and hands each joint's block AᵀA (weighted) to `addBlock`.
  template <class AddBlock>
  void addPoseTerm(double poseWeight, AddBlock addBlock) {
    for (int j : m_.activeJoints) {
      const int ia = 3 * m_.active[j];
      const int p = m_.parent[j];
      const Eigen::Matrix3d wpT =
          p >= 0 ? Eigen::Matrix3d(pose_.world[p].conjugate().toRotationMatrix())
                 : Eigen::Matrix3d::Identity();
      const Eigen::Vector3d& phi = pose_.poseResidual[j];
      const Eigen::Matrix3d a = leftJacobianInverse(phi) * wpT;
      addBlock(ia, Eigen::Matrix3d(poseWeight * a.transpose() * a));
      g_.segment<3>(ia) += poseWeight * a.transpose() * phi;
    }
  }

  // The cost at p (after p.forward), keeping the pull's residuals for the next assembly.
  double costOf(Pose& p, const FrameTargets& t, const std::vector<Eigen::Quaterniond>& reference,
                double poseWeight) const {
    double c = 0;
    for (int k = 0; k < m_.joints; ++k)
      if (t.weight[k] > 0) c += t.weight[k] * (p.position[k] - t.point[k]).squaredNorm();
    if (poseWeight == 0) return c;
    for (int j : m_.activeJoints) {
      p.poseResidual[j] = logMap(p.local[j] * reference[j].conjugate());
      c += poseWeight * p.poseResidual[j].squaredNorm();
    }
    return c;
  }

  // Scalar code: written with Eigen temporaries, every block re-read a 3-vector half-stored to
  // the stack (a store-forwarding stall per block, a sixth of the assembly's time).
  void assembleCouplings() {
    const int rotations = static_cast<int>(m_.activeJoints.size());
    for (int j : m_.activeJoints) {
      const int node = m_.active[j];
      const Eigen::Vector3d& q = relative_[j];
      const Eigen::Vector3d& s1 = subtreeFirstMoment_[j];
      const Eigen::Matrix3d& s2 = subtreeSecondMoment_[j];
      // Σ w (p − p_a)(p − p_j)ᵀ = (S2 − S1 qᵀ) − a (S1 − S0 q)ᵀ = base − a uᵀ.
      double base[3][3], u[3];
      for (int r = 0; r < 3; ++r) {
        u[r] = s1[r] - subtreeWeight_[j] * q[r];
        for (int c = 0; c < 3; ++c) base[r][c] = s2(r, c) - s1[r] * q[c];
      }
      const double trace = base[0][0] + base[1][1] + base[2][2];
      for (int i = 0; i < tree_.depth(node); ++i) {
        const int above = tree_.ancestor(node, i);
        TreeBlockCholesky::Block block = tree_.coupling(node, i);
        if (above >= rotations) {
          block = cross(Eigen::Vector3d(u[0], u[1], u[2]));
          continue;
        }
        // trace(m)·I − m with m = base − a uᵀ.
        const Eigen::Vector3d& a = relative_[m_.activeJoints[above]];
        const double diagonal = trace - (a[0] * u[0] + a[1] * u[1] + a[2] * u[2]);
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            block(r, c) = (r == c ? diagonal : 0.0) - base[r][c] + a[r] * u[c];
      }
    }
  }

  void applyStep(Pose& p, const Eigen::VectorXd& step) const {
    const int rootBase = 3 * static_cast<int>(m_.activeJoints.size());
    for (std::size_t r = 0; r < m_.roots.size(); ++r)
      if (m_.skeleton->hasAnimatedTranslation(m_.roots[r]))
        p.translation[m_.roots[r]] += step.segment<3>(rootBase + 3 * static_cast<int>(r));
    // ω is in world axes at the joint; in the parent's frame it is W_pᵀ ω.
    for (int j : m_.activeJoints) {
      const int par = m_.parent[j];
      const Eigen::Quaterniond wp = par >= 0 ? pose_.world[par] : Eigen::Quaterniond::Identity();
      const Eigen::Vector3d omega =
          wp.conjugate() * Eigen::Vector3d(step.segment<3>(3 * m_.active[j]));
      p.local[j] = (expMap(omega) * p.local[j]).normalized();
      limits_.apply(j, p.local[j]);
    }
  }

  const Model& m_;
  const IkOptions& options_;
  const LimitProjector& limits_;
  Pose pose_, trial_;
  TreeBlockCholesky tree_;  // dense solves: the couplings and the factor
  Eigen::VectorXd g_, step_, damping_;
  // Per 3-unknown block: H's diagonal, the pose term's share of it; per joint: subtree sums.
  std::vector<Eigen::Matrix3d> block_, poseBlock_;
  std::vector<Eigen::Vector3d> relative_, sum_, moment_;
  // Iterative solves.
  std::vector<Eigen::Matrix3d> preconditioner_;
  Eigen::VectorXd residual_, direction_, product_, scaled_;
  std::vector<Eigen::Vector3d> spin_, lever_;
  std::vector<double> subtreeWeight_;
  std::vector<Eigen::Vector3d> subtreeFirstMoment_;
  std::vector<Eigen::Matrix3d> subtreeSecondMoment_;
};

std::vector<int> contiguousRuns(const std::vector<char>& flags, std::vector<int>& ends) {
  std::vector<int> starts;
  ends.clear();
  for (int f = 0; f < static_cast<int>(flags.size()); ++f) {
    if (flags[f] && (f == 0 || !flags[f - 1])) starts.push_back(f);
    if (flags[f] && (f + 1 == static_cast<int>(flags.size()) || !flags[f + 1])) ends.push_back(f);
  }
  return starts;
}

// The largest distance a joint travels from one frame to the next; with `counted`, only steps
// between two counted frames.
double largestFrameMove(const Trajectories& positions, int joint,
                        const std::vector<char>* counted = nullptr) {
  const int frames = positions.frameCount();
  if (frames < 2) return 0;
  const Eigen::VectorXd steps =
      (positions.joint(joint).bottomRows(frames - 1) - positions.joint(joint).topRows(frames - 1))
          .rowwise()
          .norm();
  if (!counted) return steps.maxCoeff();
  double largest = 0;
  for (int f = 0; f + 1 < frames; ++f)
    if ((*counted)[f] && (*counted)[f + 1]) largest = std::max(largest, steps[f]);
  return largest;
}

// footSkate over the contact frames that are `counted` (with the next frame, for the step).
double footSkateOver(const FootContacts& contacts, const Trajectories& positions, double fps,
                     const std::vector<char>& counted) {
  double total = 0;
  long count = 0;
  for (std::size_t i = 0; i < contacts.feet.size(); ++i) {
    const auto& c = contacts.contact[i];
    for (int f = 0; f + 1 < static_cast<int>(c.size()); ++f) {
      if (!c[f] || !counted[f] || !counted[f + 1]) continue;
      for (int j : contacts.feet[i]) {
        const Eigen::Vector3d d = positions.position(j, f + 1) - positions.position(j, f);
        total += std::hypot(d.x(), d.z()) * fps;
        ++count;
      }
    }
  }
  return count ? total / static_cast<double>(count) : 0.0;
}

// Holds each planted foot still over its contact and, given a speed limit, keeps it from moving
// faster than `speedLimit` × the joint's largest per-frame move in the input.
//
// Over a contact the foot's joints are pulled to the mean of their targets over it, with
// contactWeight. The hold eases in before the contact and out after it (smoothstep on the offset
// and on the weight) over as many frames as keep the hold's own speed within kHoldSpeedShare of
// the input's largest per-frame move (at least kHoldBlendS, at most half the swing to the
// neighbouring contact), so a released foot catches up with its target instead of popping to it.
// Where a swing would still be too fast, that swing's edit (target − input) is scaled down by the
// largest factor that keeps it within the limit; the factor changes only while the foot is held.
constexpr double kHoldBlendS = 0.1;
constexpr double kHoldSpeedShare = 0.25;

// How much of the feet's hold applies on each frame when the caller gives none: all of it where
// the targets move the body, none where they are the input's own positions (beyond `same`), so
// an edit of some frames leaves every other frame as recorded, planted feet included (a hold
// there would pin each contact to its mean and change the frames). Inside the edited frames the
// hold eases in over kHoldBlendS from each unedited neighbour (not from the take's ends), as the
// edit itself does. Empty when every frame is edited (a whole-take filter): all of it.
std::vector<double> holdScaleOfEdit(const Trajectories& targets, const Trajectories& input,
                                    double fps, double same) {
  const int frames = targets.frameCount(), n = targets.jointCount();
  std::vector<char> edited(static_cast<std::size_t>(frames), 0);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < n && !edited[f]; ++j)
      edited[f] = (targets.position(j, f) - input.position(j, f)).norm() > same;
  if (std::all_of(edited.begin(), edited.end(), [](char e) { return e != 0; })) return {};
  // Frames to the nearest unedited frame before and after (frames + 1: none on that side).
  std::vector<int> before(static_cast<std::size_t>(frames)), after(before.size());
  for (int f = 0; f < frames; ++f)
    before[f] = !edited[f] ? 0 : f == 0 ? frames + 1 : std::min(frames + 1, before[f - 1] + 1);
  for (int f = frames - 1; f >= 0; --f)
    after[f] = !edited[f]        ? 0
               : f == frames - 1 ? frames + 1
                                 : std::min(frames + 1, after[f + 1] + 1);
  const double ease = std::max(1.0, kHoldBlendS * fps);
  std::vector<double> scale(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f)
    scale[f] = smoothstep(std::min(1.0, std::min(before[f], after[f]) / (ease + 1)));
  return scale;
}

void holdPlantedFeet(const FootContacts& contacts, const Trajectories& targets,
                     const Trajectories& input, double fps, double contactWeight, double speedLimit,
                     const std::vector<double>& holdScale, const std::vector<double>& limitScale,
                     Trajectories& goal, std::vector<double>& weight) {
  const int frames = targets.frameCount();
  auto scaleAt = [&](int f) { return holdScale.empty() ? 1.0 : holdScale[f]; };
  const int n = targets.jointCount();
  // The speed limit of joint j at frame f (the move from f − 1 to f), in file units per frame.
  auto limitAt = [&](int j, int f, double fastest) {
    return speedLimit * fastest *
           (limitScale.empty() ? 1.0 : limitScale[static_cast<std::size_t>(f) * n + j]);
  };
  for (std::size_t i = 0; i < contacts.feet.size(); ++i) {
    std::vector<int> ends;
    std::vector<int> starts = contiguousRuns(contacts.contact[i], ends);
    // A foot that leaves the ground for less than kHoldBlendS is still on it (the detector's
    // chatter): one hold, not two with no room to pass from one to the other.
    for (std::size_t r = 1; r < starts.size();)
      if (starts[r] - ends[r - 1] - 1 < kHoldBlendS * fps) {
        ends[r - 1] = ends[r];
        starts.erase(starts.begin() + static_cast<std::ptrdiff_t>(r));
        ends.erase(ends.begin() + static_cast<std::ptrdiff_t>(r));
      } else {
        ++r;
      }
    const int runs = static_cast<int>(starts.size());
    if (runs == 0) continue;
    for (int j : contacts.feet[i]) {
      const double fastest = std::max(largestFrameMove(input, j), 1e-12);
      std::vector<Eigen::Vector3d> planted(runs);
      std::vector<int> in(runs), out(runs);
      for (int r = 0; r < runs; ++r) {
        planted[r].setZero();
        for (int f = starts[r]; f <= ends[r]; ++f) planted[r] += targets.position(j, f);
        planted[r] /= ends[r] - starts[r] + 1;
      }
      for (int r = 0; r < runs; ++r) {
        // smoothstep's steepest slope is 1.5 × the offset over the blend's length.
        auto blendFrames = [&](int frame, int room) {
          const double offset = (planted[r] - targets.position(j, frame)).norm();
          const double wanted =
              std::max(kHoldBlendS * fps, 1.5 * offset / (kHoldSpeedShare * fastest));
          return std::min(static_cast<int>(std::ceil(wanted)), room);
        };
        // Each blend has at most half the swing to the neighbouring contact, or the take's end.
        in[r] = blendFrames(starts[r], r == 0 ? starts[r] : (starts[r] - ends[r - 1] - 1) / 2);
        out[r] = blendFrames(
            ends[r], r + 1 == runs ? frames - 1 - ends[r] : (starts[r + 1] - ends[r] - 1) / 2);
      }
      // The goal of frame f with the swing's edit scaled by `scale`, and how much of a hold is
      // on it; `next` is the contact at or after f (runs past the last).
      auto goalAt = [&](int f, int next, double scale, double& held) -> Eigen::Vector3d {
        const Eigen::Vector3d free =
            input.position(j, f) + scale * (targets.position(j, f) - input.position(j, f));
        held = 0;
        int r = -1;
        if (next < runs && f >= starts[next]) {
          held = 1;
          r = next;
        } else if (next < runs && starts[next] - f <= in[next]) {
          r = next;
          held = smoothstep(1 - (starts[next] - f) / (in[next] + 1.0));
        } else if (next > 0 && f - ends[next - 1] <= out[next - 1]) {
          r = next - 1;
          held = smoothstep(1 - (f - ends[r]) / (out[r] + 1.0));
        }
        held *= scaleAt(f);
        return r < 0 ? free : Eigen::Vector3d(free + held * (planted[r] - free));
      };
      // Swings: the frames between contacts (and before the first, after the last).
      for (int next = 0; next <= runs; ++next) {
        const int first = next == 0 ? 0 : ends[next - 1] + 1;
        const int last = next == runs ? frames - 1 : starts[next] - 1;
        if (first > last) continue;
        // Its fastest step over the limit there, the steps into and out of the holds included.
        auto fastestStep = [&](double scale) {
          double held = 0, worst = 0;
          const int from = std::max(0, first - 1), to = std::min(frames - 1, last + 1);
          Eigen::Vector3d previous = goalAt(from, from < first ? next - 1 : next, scale, held);
          for (int f = from + 1; f <= to; ++f) {
            const Eigen::Vector3d p = goalAt(f, next, scale, held);
            worst = std::max(worst, (p - previous).norm() / limitAt(j, f, fastest));
            previous = p;
          }
          return worst;
        };
        double scale = 1;
        if (speedLimit > 0 && fastestStep(1) > 1) {
          double lo = 0, hi = 1;
          for (int k = 0; k < 20; ++k) {
            const double mid = 0.5 * (lo + hi);
            (fastestStep(mid) > 1 ? hi : lo) = mid;
          }
          scale = lo;
        }
        for (int f = first; f <= last; ++f) {
          double held = 0;
          goal.setPosition(j, f, goalAt(f, next, scale, held));
          weight[static_cast<std::size_t>(f) * n + j] *= 1 + held * (contactWeight - 1);
        }
      }
      for (int r = 0; r < runs; ++r)
        for (int f = starts[r]; f <= ends[r]; ++f) {
          const double held = scaleAt(f);
          goal.setPosition(j, f,
                           targets.position(j, f) + held * (planted[r] - targets.position(j, f)));
          weight[static_cast<std::size_t>(f) * n + j] *= 1 + held * (contactWeight - 1);
        }
      // Whatever the holds and the swing's edit add up to, the goal never moves faster than the
      // limit: where it would, it follows at the limit and catches up. (Its weight stays: a
      // goal that lags in a jump, held hard, would wrench the leg.)
      if (speedLimit > 0) {
        Eigen::Vector3d previous = goal.position(j, 0);
        for (int f = 1; f < frames; ++f) {
          Eigen::Vector3d step = goal.position(j, f) - previous;
          const double length = step.norm(), limit = limitAt(j, f, fastest);
          if (length > limit) step *= limit / length;
          previous += step;
          goal.setPosition(j, f, previous);
        }
      }
    }
  }
}

}  // namespace

FootContacts detectFootContacts(const Skeleton& skeleton, const Trajectories& positions, double fps,
                                double heightMetres, double speedMetresPerSecond) {
  FootContacts out;
  std::vector<int> left, right;
  for (int j = 0; j < skeleton.jointCount(); ++j) {
    if (!isFootName(skeleton.name(j))) continue;
    const int side = sideOf(skeleton.name(j));
    if (side < 0) left.push_back(j);
    if (side > 0) right.push_back(j);
  }
  for (auto* foot : {&left, &right})
    if (!foot->empty()) out.feet.push_back(*foot);
  const int frames = positions.frameCount();
  const double unit = skeleton.lengthUnit().metresPerUnit;
  const double height = heightMetres / unit;
  const double speed = speedMetresPerSecond / unit;
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& foot : out.feet)
    for (int j : foot) lowest = std::min(lowest, positions.channel(j, 1).minCoeff());
  for (const auto& foot : out.feet) {
    std::vector<char> contact(frames, 0);
    for (int f = 0; f < frames; ++f) {
      double low = std::numeric_limits<double>::infinity();
      double fastest = 0;
      for (int j : foot) {
        low = std::min(low, positions.position(j, f).y());
        const int g = f + 1 < frames ? f + 1 : f - 1;
        if (g < 0) continue;
        const Eigen::Vector3d d = positions.position(j, g) - positions.position(j, f);
        fastest = std::max(fastest, std::hypot(d.x(), d.z()) * fps);
      }
      contact[f] = low - lowest < height && fastest < speed;
    }
    out.contact.push_back(std::move(contact));
  }
  return out;
}

double footSkate(const FootContacts& contacts, const Trajectories& positions, double fps) {
  // A stance frame, and the step off the last one.
  return footSkateOver(contacts, positions, fps,
                       std::vector<char>(static_cast<std::size_t>(positions.frameCount()), 1));
}

namespace {

// A foot that the solve moved faster than its limit allows (the body pulled it, or a leg pulled
// past its reach stopped converging): the frames around it are solved again, with a lower speed
// limit for that foot's goals and a larger iteration budget.
struct FootRework {
  std::vector<double> limitScale;  // frame-major, per joint: × the speed limit (1: as asked)
  // Per chunk: solved with kReworkBudgetScale from its first rework on; solved again in this
  // round, whatever its goals.
  std::vector<char> thorough, again;
};
// Measured on CMU 02_04 (a jump) and 05_06 (a dance's kick): a leg the body drags at take-off
// moves its foot up to ~10 % faster than the foot's slowed goal; a leg stretched past its reach
// needs about four times the usual iterations before its foot stops jittering.
constexpr double kFootPullAllowance = 0.05;  // × the input's fastest, over the speed limit
constexpr int kReworkBudgetScale = 4;
constexpr int kFootReworkRounds = 3;
constexpr double kFootReworkWindowS = 0.25;  // the frames around a fast step whose limit drops

IkResult solveIkPass(const Skeleton& skeleton, const Motion& original, const Trajectories& targets,
                     const IkOptions& options, const FootRework* rework) {
  if (targets.jointCount() != skeleton.jointCount() ||
      targets.frameCount() != original.frameCount())
    throw std::logic_error("IK targets must have one trajectory per joint and one row per frame");
  if (!targets.data().allFinite()) throw InputError("IK targets contain non-finite values");
  if (!options.jointWeights.empty() &&
      static_cast<int>(options.jointWeights.size()) != skeleton.jointCount())
    throw std::logic_error("IK joint weights: one per joint");
  if (!options.footHoldScale.empty() &&
      static_cast<int>(options.footHoldScale.size()) != original.frameCount())
    throw std::logic_error("IK foot hold scale: one per frame");

  // Work on the BVH layout of the take (identical world motion); limits come from the original.
  // A take in that layout already (every take trajex::ops reads) is used as it is: a copy of
  // CMU 86_01 costs a few milliseconds per pass of an edit.
  std::optional<SkeletalMotion> converted;
  if (!skeleton.isBvhCompatible()) converted = toBvhLayout(skeleton, original);
  const Skeleton& s = converted ? converted->skeleton : skeleton;
  const Motion& m0 = converted ? converted->motion : original;
  const Model model = buildModel(s, options.linearSolver);
  LimitProjector limits{&skeleton, options.jointLimits};
  const int frames = original.frameCount();
  const int n = s.jointCount();

  // Targets and weights per frame, with planted feet held where they land.
  std::vector<double> baseWeight(n, 1.0);
  if (!options.jointWeights.empty()) baseWeight = options.jointWeights;
  Trajectories goal = targets;
  std::vector<double> weight(static_cast<std::size_t>(n) * frames);
  if (!options.frameWeights.empty()) {
    if (options.frameWeights.size() != weight.size())
      throw std::logic_error("IK frame weights: one per frame and joint");
    weight = options.frameWeights;
  } else {
    for (int f = 0; f < frames; ++f)
      for (int j = 0; j < n; ++j) weight[static_cast<std::size_t>(f) * n + j] = baseWeight[j];
  }
  if (options.inputPositions &&
      (options.inputPositions->frameCount() != frames || options.inputPositions->jointCount() != n))
    throw std::logic_error("IK input positions: one trajectory per joint and one row per frame");
  const Trajectories computedPositions =
      options.inputPositions ? Trajectories() : jointPositions(s, m0);
  const Trajectories& originalPositions =
      options.inputPositions ? *options.inputPositions : computedPositions;
  const FootContacts contacts =
      options.contacts.feet.empty()
          ? detectFootContacts(skeleton, originalPositions, original.fps())
          : options.contacts;
  const double same = 1e-12 * std::max(1.0, originalPositions.data().cwiseAbs().maxCoeff());
  if (options.keepFeet)
    holdPlantedFeet(contacts, targets, originalPositions, original.fps(), options.contactWeight,
                    options.footSpeedLimit,
                    options.footHoldScale.empty()
                        ? holdScaleOfEdit(targets, originalPositions, original.fps(), same)
                        : options.footHoldScale,
                    rework ? rework->limitScale : std::vector<double>{}, goal, weight);

  // Frames whose goals are the input's own positions keep the input pose exactly (it is the
  // solution: no residual, no pull): an edit confined to a few frames leaves every other frame
  // as it was, instead of carrying the solver's corrections on.
  std::vector<char> untouched(frames, 1);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < n && untouched[f]; ++j)
      untouched[f] = (goal.position(j, f) - originalPositions.position(j, f)).norm() <= same;

  std::vector<Eigen::Quaterniond> rotations(static_cast<std::size_t>(n) * frames);
  std::vector<Eigen::Vector3d> translations(rotations.size());
  std::vector<int> iterations(frames, 0);
  constexpr int kChunk = kIkChunkFrames;
  constexpr int kRunIn = kIkRunInFrames;
  // The run-in's frames are discarded: only the last few, whose solution the first kept frame
  // starts from, are polished.
  constexpr int kPolishedRunIn = 2;
  const int chunks = (frames + kChunk - 1) / kChunk;
  // What becomes of each chunk: solved; taken from options.previous, which solved it for the
  // same goals and weights (its run-in frames included); or, outside options.solveOnly, kept
  // in the original pose.
  enum class Fate : char { Solve, Reuse, Keep };
  std::vector<Fate> fate(static_cast<std::size_t>(chunks), Fate::Solve);
  if (!options.solveOnly.empty() && frames > 0) {
    std::fill(fate.begin(), fate.end(), Fate::Keep);
    for (const FrameRange& r : options.solveOnly) {
      const int first = std::clamp(r.first, 0, frames - 1);
      const int last = std::clamp(r.last, first, frames - 1);
      for (int c = first / kChunk; c <= last / kChunk; ++c) fate[c] = Fate::Solve;
    }
  }
  const IkResult* earlier = options.previous;
  if (earlier && (earlier->goal.frameCount() != frames || earlier->goal.jointCount() != n ||
                  earlier->weight.size() != weight.size() ||
                  static_cast<int>(earlier->solved.size()) != frames))
    earlier = nullptr;
  if (earlier)
    for (int c = 0; c < chunks; ++c) {
      if (rework && rework->again[c]) continue;
      const int first = c * kChunk, last = std::min(frames, first + kChunk);
      const int start = std::max(0, first - kRunIn);
      const auto rows = [&](const Trajectories& t) {
        return t.data().middleRows(start, last - start).array();
      };
      const auto from = static_cast<std::ptrdiff_t>(start) * n;
      const auto to = static_cast<std::ptrdiff_t>(last) * n;
      if (std::all_of(earlier->solved.begin() + first, earlier->solved.begin() + last,
                      [](char done) { return done != 0; }) &&
          (rows(earlier->goal) == rows(goal)).all() &&
          std::equal(weight.begin() + from, weight.begin() + to, earlier->weight.begin() + from))
        fate[c] = Fate::Reuse;
    }
  std::vector<int> solving;
  for (int c = 0; c < chunks; ++c)
    if (fate[c] == Fate::Solve) solving.push_back(c);
  std::vector<char> solved(static_cast<std::size_t>(frames), 1);
  for (int f = 0; f < frames; ++f) solved[f] = fate[f / kChunk] != Fate::Keep;
  const int toSolve = static_cast<int>(solving.size());

  std::atomic<int> chunksDone{0};
  std::atomic<bool> cancelled{false};
  // An arena of its own when a thread count is given: unlike a global_control it does not
  // touch other solves running at the same time (a batch runs several takes at once).
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, toSolve), [&](const tbb::blocked_range<int>& range) {
          FrameSolver solver(model, options, limits);
          std::vector<Eigen::Quaterniond> reference(n);
          std::vector<Eigen::Vector3d> point(n);
          std::vector<double> w(n);
          std::vector<Eigen::Quaterniond> previous(n);
          std::vector<Eigen::Vector3d> previousTranslation(n);
          for (int k = range.begin(); k != range.end(); ++k) {
            if (cancelled) return;
            const int first = solving[k] * kChunk;
            const int last = std::min(frames, first + kChunk);
            // A chunk starts a few frames early and discards them, so it joins the previous chunk
            // on the same branch of the solution (no seam), whatever thread solves it.
            const int start = std::max(0, first - kRunIn);
            Pose& pose = solver.pose();
            for (int f = start; f < last; ++f) {
              for (int j = 0; j < n; ++j) {
                reference[j] = m0.localRotation(j, f);
                point[j] = goal.position(j, f);
                w[j] = weight[static_cast<std::size_t>(f) * n + j];
              }
              // Start: the original pose with the previous frame's correction carried over.
              for (int j = 0; j < n; ++j) {
                pose.translation[j] = m0.localTranslation(j, f);
                if (f == start) {
                  pose.local[j] = reference[j];
                } else {
                  const Eigen::Quaterniond correction =
                      m0.localRotation(j, f - 1).conjugate() * previous[j];
                  pose.local[j] = (reference[j] * correction).normalized();
                }
              }
              for (int r : model.roots)
                if (s.hasAnimatedTranslation(r) && f > start)
                  pose.translation[r] = previousTranslation[r] +
                                        (m0.localTranslation(r, f) - m0.localTranslation(r, f - 1));
              if (untouched[f]) {
                for (int j = 0; j < n; ++j) pose.local[j] = reference[j];
                for (int r : model.roots) pose.translation[r] = m0.localTranslation(r, f);
              }
              const int used =
                  untouched[f]
                      ? 0
                      : solver.solve(
                            {point.data(), w.data()}, reference, f == start,
                            rework && rework->thorough[solving[k]] ? kReworkBudgetScale : 1,
                            f >= first - kPolishedRunIn);
              for (int j = 0; j < n; ++j) {
                Eigen::Quaterniond q = pose.local[j];
                // Keep the sign continuous over time: q and −q are the same rotation.
                if (f > start && q.dot(previous[j]) < 0) q.coeffs() *= -1;
                previous[j] = q;
                previousTranslation[j] = pose.translation[j];
                if (f < first) continue;
                rotations[static_cast<std::size_t>(j) * frames + f] = q;
                translations[static_cast<std::size_t>(j) * frames + f] = pose.translation[j];
              }
              if (f >= first) iterations[f] = used;
            }
            if (options.progress && !options.progress(++chunksDone, toSolve)) cancelled = true;
          }
        });
  });
  if (cancelled) throw IkCancelled();

  IkResult result;
  result.skeleton = s;
  if (toSolve == chunks) {
    result.motion = Motion::fromPose(s, original.frameTime(), rotations, translations);
    result.positions = jointPositions(s, result.motion);
  } else {
    // Only what was solved is encoded; the rest is the earlier solve's or the original.
    result.motion = earlier ? earlier->motion : m0;
    result.positions = earlier ? earlier->positions : originalPositions;
    for (int c = 0; c < chunks; ++c) {
      const int first = c * kChunk, count = std::min(frames, first + kChunk) - first;
      if (fate[c] == Fate::Solve) {
        result.motion.setFrames(s, first, count, rotations, translations);
        jointPositions(s, result.motion, first, count, result.positions);
      } else if (fate[c] == Fate::Keep && earlier) {
        result.motion.copyFrames(m0, first, count);
        result.positions.data().middleRows(first, count) =
            originalPositions.data().middleRows(first, count);
      }
    }
    // Frames after a chunk solved now were encoded apart from it.
    for (int c = 1; c < chunks; ++c)
      if (fate[c - 1] == Fate::Solve && fate[c] != Fate::Solve)
        result.motion.mendChannels(s, c * kChunk);
  }
  result.goal = std::move(goal);
  result.weight = std::move(weight);
  // Over the frames solved (all of them but in a preview).
  IkReport& report = result.report;
  report.trackingRms.assign(n, 0);
  report.trackingMax.assign(n, 0);
  const int solvedFrames = static_cast<int>(std::count(solved.begin(), solved.end(), 1));
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd err = (result.positions.joint(j) - targets.joint(j)).rowwise().norm();
    double squares = 0;
    for (int f = 0; f < frames; ++f)
      if (solved[f]) {
        squares += err[f] * err[f];
        report.trackingMax[j] = std::max(report.trackingMax[j], err[f]);
      }
    report.trackingRms[j] = solvedFrames ? std::sqrt(squares / solvedFrames) : 0;
    const int p = s.parent(j);
    if (p < 0) continue;
    const Eigen::VectorXd after =
        (result.positions.joint(j) - result.positions.joint(p)).rowwise().norm();
    const Eigen::VectorXd before =
        (originalPositions.joint(j) - originalPositions.joint(p)).rowwise().norm();
    for (int f = 0; f < frames; ++f)
      if (solved[f] && before[f] > 1e-9 * model.scale)
        report.boneLengthError =
            std::max(report.boneLengthError, std::abs(after[f] / before[f] - 1));
  }
  const double fps = original.fps();
  report.footSkateInput = footSkateOver(contacts, originalPositions, fps, solved);
  report.footSkateTargets = footSkateOver(contacts, targets, fps, solved);
  report.footSkateResult = footSkateOver(contacts, result.positions, fps, solved);
  for (const auto& foot : contacts.feet)
    for (int j : foot) {
      const double input = largestFrameMove(originalPositions, j);
      if (input > 1e-9 * model.scale)
        report.footMoveOverInput = std::max(report.footMoveOverInput,
                                            largestFrameMove(result.positions, j, &solved) / input);
    }
  double sum = 0;
  int solvedNow = 0;
  for (int f = 0; f < frames; ++f)
    if (fate[f / kChunk] == Fate::Solve) {
      sum += iterations[f];
      ++solvedNow;
      report.maxIterationsUsed = std::max(report.maxIterationsUsed, iterations[f]);
    }
  report.meanIterations = solvedNow ? sum / solvedNow : 0;
  result.solved = std::move(solved);
  return result;
}

// Where the result moves a foot joint faster than (limit + kFootPullAllowance) × the input's
// fastest move of it, lowers that foot's limit around the step by the excess and marks the chunk
// for a thorough solve. False when no foot is too fast.
bool reworkFastFeet(const IkResult& result, const Trajectories& input, const FootContacts& contacts,
                    double speedLimit, double fps, FootRework& rework) {
  const int frames = input.frameCount(), n = input.jointCount();
  const int window = static_cast<int>(std::ceil(kFootReworkWindowS * fps));
  std::fill(rework.again.begin(), rework.again.end(), 0);
  bool any = false;
  for (const auto& foot : contacts.feet) {
    // The largest excess of the foot's joints at each frame (1: within the bound).
    std::vector<double> excess(static_cast<std::size_t>(frames), 1.0);
    for (int j : foot) {
      const double fastest = largestFrameMove(input, j);
      if (fastest <= 0) continue;
      for (int f = 1; f < frames; ++f) {
        if (!result.solved[f] || !result.solved[f - 1]) continue;
        const double step =
            (result.positions.position(j, f) - result.positions.position(j, f - 1)).norm();
        if (step > (speedLimit + kFootPullAllowance) * fastest)
          excess[f] = std::max(excess[f], step / (speedLimit * fastest));
      }
    }
    // Each fast step lowers the limit around it by its own excess, from the limit its frame
    // had before this round (the lowest where windows overlap): all are found first.
    std::vector<std::pair<int, std::vector<double>>> lowered;
    for (int f = 1; f < frames; ++f) {
      if (excess[f] <= 1) continue;
      any = true;
      for (int c : {(f - 1) / kIkChunkFrames, f / kIkChunkFrames})
        rework.thorough[c] = rework.again[c] = 1;
      std::vector<double> scales;
      for (int j : foot)
        scales.push_back(rework.limitScale[static_cast<std::size_t>(f) * n + j] / excess[f]);
      lowered.emplace_back(f, std::move(scales));
    }
    for (const auto& [f, scales] : lowered)
      for (std::size_t k = 0; k < foot.size(); ++k)
        for (int g = std::max(0, f - window); g <= std::min(frames - 1, f + window); ++g) {
          double& scale = rework.limitScale[static_cast<std::size_t>(g) * n + foot[k]];
          scale = std::min(scale, scales[k]);
        }
  }
  return any;
}

}  // namespace

IkResult solveIk(const Skeleton& skeleton, const Motion& original, const Trajectories& targets,
                 const IkOptions& options) {
  if (!options.keepFeet || options.footSpeedLimit <= 0)
    return solveIkPass(skeleton, original, targets, options, nullptr);
  // The input's positions and contacts once, for every round.
  IkOptions o = options;
  Trajectories input;
  if (!o.inputPositions) {
    input = jointPositions(skeleton, original);
    o.inputPositions = &input;
  }
  if (o.contacts.feet.empty())
    o.contacts = detectFootContacts(skeleton, *o.inputPositions, original.fps());
  IkResult result = solveIkPass(skeleton, original, targets, o, nullptr);
  const int frames = original.frameCount(), n = skeleton.jointCount();
  const auto chunks = static_cast<std::size_t>((frames + kIkChunkFrames - 1) / kIkChunkFrames);
  FootRework rework{std::vector<double>(static_cast<std::size_t>(frames) * n, 1.0),
                    std::vector<char>(chunks), std::vector<char>(chunks)};
  for (int round = 0; round < kFootReworkRounds; ++round) {
    if (!reworkFastFeet(result, *o.inputPositions, o.contacts, o.footSpeedLimit, original.fps(),
                        rework))
      break;
    // Only the chunks whose goals or budget changed are solved again.
    o.previous = &result;
    IkResult next = solveIkPass(skeleton, original, targets, o, &rework);
    next.report.meanIterations = result.report.meanIterations;  // of the whole solve
    next.report.maxIterationsUsed =
        std::max(next.report.maxIterationsUsed, result.report.maxIterationsUsed);
    result = std::move(next);
  }
  return result;
}

namespace ik_detail {

namespace {
FrameSolver makeSolver(const Model& model, const std::vector<Eigen::Quaterniond>& local,
                       const std::vector<Eigen::Vector3d>& translation) {
  static const IkOptions options;
  static const LimitProjector noLimits;
  FrameSolver solver(model, options, noLimits);
  solver.pose().local = local;
  solver.pose().translation = translation;
  return solver;
}
}  // namespace

int unknownCount(const Skeleton& s) {
  return buildModel(s).unknowns;
}

std::vector<Eigen::Vector3d> positions(const Skeleton& s,
                                       const std::vector<Eigen::Quaterniond>& local,
                                       const std::vector<Eigen::Vector3d>& translation) {
  const Model model = buildModel(s);
  FrameSolver solver = makeSolver(model, local, translation);
  solver.pose().forward(model);
  return solver.pose().position;
}

Eigen::MatrixXd positionJacobian(const Skeleton& s, const std::vector<Eigen::Quaterniond>& local,
                                 const std::vector<Eigen::Vector3d>& translation) {
  const Model model = buildModel(s);
  const std::vector<Eigen::Vector3d> p = positions(s, local, translation);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3 * model.joints, model.unknowns);
  for (int k = 0; k < model.joints; ++k) {
    if (model.rootSlot[k] >= 0) j.block<3, 3>(3 * k, model.rootSlot[k]).setIdentity();
    for (int a = model.parent[k]; a >= 0; a = model.parent[a])
      if (model.active[a] >= 0) j.block<3, 3>(3 * k, 3 * model.active[a]) = -cross(p[k] - p[a]);
  }
  return j;
}

void applyUpdate(const Skeleton& s, std::vector<Eigen::Quaterniond>& local,
                 std::vector<Eigen::Vector3d>& translation, const Eigen::VectorXd& step) {
  const Model model = buildModel(s);
  FrameSolver solver = makeSolver(model, local, translation);
  solver.step(step);
  local = solver.pose().local;
  translation = solver.pose().translation;
}

void normalEquations(const Skeleton& s, const std::vector<Eigen::Quaterniond>& local,
                     const std::vector<Eigen::Vector3d>& translation,
                     const std::vector<Eigen::Vector3d>& targets,
                     const std::vector<double>& weights, Eigen::MatrixXd& h, Eigen::VectorXd& g) {
  const Model model = buildModel(s);
  FrameSolver solver = makeSolver(model, local, translation);
  solver.linearise({targets.data(), weights.data()}, local, 0.0, h, g);
}

void matrixFreeNormalEquations(const Skeleton& s, const std::vector<Eigen::Quaterniond>& local,
                               const std::vector<Eigen::Vector3d>& translation,
                               const std::vector<Eigen::Vector3d>& targets,
                               const std::vector<double>& weights, Eigen::MatrixXd& h,
                               Eigen::VectorXd& g, Eigen::MatrixXd& blockDiagonal) {
  const Model model = buildModel(s, IkLinearSolver::Iterative);
  FrameSolver solver = makeSolver(model, local, translation);
  solver.linearise({targets.data(), weights.data()}, local, 0.0, h, g);
  blockDiagonal = solver.blockDiagonal();
}

}  // namespace ik_detail

}  // namespace trajex::core
