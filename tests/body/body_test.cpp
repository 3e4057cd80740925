// Bodies: the mesh trajex builds around a skeleton (closed, oriented, not self-intersecting, of
// the skeleton's stature), its weights, and the skinning that poses it.

#include "trajex/core/body.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "test_data.h"
#include "trajex/body/body_builder.h"
#include "trajex/core/io/reader.h"
#include "trajex/core/joint_names.h"
#include "trajex/core/kinematics.h"
#include "trajex/core/retarget.h"
#include "trajex/ops/retarget.h"

namespace trajex {
namespace {

std::string demoWalk() {
  return test::projectDataDir() + "/demo/walk.bvh";
}

// Vertical extent of the rest mesh, in metres.
double meshHeight(const core::BodyMesh& mesh, double metresPerUnit) {
  float lo = mesh.vertices[0].y(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = std::min(lo, v.y());
    hi = std::max(hi, v.y());
  }
  return (hi - lo) * metresPerUnit;
}

void expectGoodMesh(const core::BodyMesh& mesh) {
  const body::MeshCheck check = body::checkMesh(mesh);
  EXPECT_EQ(check.boundaryEdges, 0);
  EXPECT_EQ(check.nonManifoldEdges, 0);
  EXPECT_EQ(check.misorientedEdges, 0);
  EXPECT_GT(check.signedVolume, 0) << "faces must wind counter-clockwise seen from outside";
  EXPECT_EQ(check.selfIntersections, 0);
  EXPECT_GE(mesh.triangleCount(), 5000);
  EXPECT_LE(mesh.triangleCount(), 20000);
  ASSERT_EQ(mesh.joints.size(), mesh.vertices.size());
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(mesh.weights[v][k], 0);
      sum += mesh.weights[v][k];
      ASSERT_LT(mesh.joints[v][k], static_cast<int>(mesh.parents.size()));
    }
    ASSERT_NEAR(sum, 1, 1e-5) << "vertex " << v;
    ASSERT_NEAR(mesh.normals[v].norm(), 1, 1e-4);
  }
}

TEST(Body, AnAdultsBodyIsClosedOrientedAndAsTallAsItsSkeleton) {
  const core::io::Take take = core::io::readTake(demoWalk());
  body::BodyReport report;
  const core::BodyMesh mesh = body::buildBody(take.skeleton, {}, &report);
  expectGoodMesh(mesh);
  const double stature = core::standingStature(take.skeleton);
  EXPECT_NEAR(report.statureMetres, stature, 1e-12);
  // Feet to the head's top: the standing stature, less the ankle's height above the floor that
  // the rest pose's straight legs make up for only in part.
  EXPECT_NEAR(meshHeight(mesh, take.skeleton.lengthUnit().metresPerUnit), stature, 0.05 * stature);
  // Mass from the CDC adult body mass index (22.6) and the stature; the mesh holds it at about a
  // human's density (1.05 kg/L), within what the blended joints, hands, feet and head add.
  EXPECT_NEAR(report.massKg, 22.59 * stature * stature, 0.02);
  EXPECT_GT(report.volumeLitres, 0.9 * report.massKg / 1.05);
  EXPECT_LT(report.volumeLitres, 1.35 * report.massKg / 1.05);
}

TEST(Body, ASixYearOldHasAChildsHeadAndBuild) {
  const core::io::Take take = core::io::readTake(demoWalk());
  ops::RetargetRequest request;
  request.age = 6;
  request.method = core::RetargetMethod::Velocity;
  const ops::RetargetResult child = ops::retarget(take, request);
  body::BodyShape shape;
  shape.ageYears = 6;
  body::BodyReport childReport, adultReport;
  const core::BodyMesh mesh = body::buildBody(child.skeleton, shape, &childReport);
  expectGoodMesh(mesh);
  const core::BodyMesh adult = body::buildBody(take.skeleton, {}, &adultReport);
  const double childStature = core::standingStature(child.skeleton);
  EXPECT_NEAR(childStature, 1.157, 0.03);  // CDC 2000 median at 6
  // 20.78 kg at 1.157 m (CDC 2000 medians): BMI 15.5.
  EXPECT_NEAR(childReport.massKg, 15.52 * childStature * childStature, 0.1);
  // The head: vertices above the neck joint, as a share of the height (0.162 at 6 against 0.127
  // for an adult, from the chin; the neck adds the same to both).
  auto headShare = [](const core::BodyMesh& m, const core::Skeleton& s) {
    const int neck = *core::landmarkJoint(s, "neck");
    float lo = m.vertices[0].y(), hi = lo;
    for (const auto& v : m.vertices) {
      lo = std::min(lo, v.y());
      hi = std::max(hi, v.y());
    }
    return (hi - m.restJoints[neck].y()) / (hi - lo);
  };
  const double childHead = headShare(mesh, child.skeleton);
  const double adultHead = headShare(adult, take.skeleton);
  EXPECT_GT(childHead, adultHead + 0.025) << childHead << " vs " << adultHead;
  // The child's own mass, at about a human's density, as the adult's is.
  EXPECT_GT(childReport.volumeLitres, 0.9 * childReport.massKg / 1.05);
  EXPECT_LT(childReport.volumeLitres, 1.35 * childReport.massKg / 1.05);
}

TEST(Body, ASkeletonWithoutLimbsIsRefused) {
  std::vector<core::Joint> joints(2);
  joints[0].name = "root";
  joints[0].channels = {core::Channel::Xposition, core::Channel::Yposition,
                        core::Channel::Zposition};
  joints[1].name = "thing";
  joints[1].parent = 0;
  joints[1].offset = Eigen::Vector3d(0, 1, 0);
  const core::Skeleton skeleton(joints, {}, core::AngleUnit::Degrees);
  EXPECT_THROW(body::buildBody(skeleton), core::InputError);
}

TEST(BodyRealData, ABandaiNamcoTakeIsBuiltFromItsFirstFramesTranslations) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const core::io::Take take =
      core::io::readTake(dir + "/bvh/bandai-namco/dataset-1_punch_normal_001.bvh");
  // Its joints sit at zero offsets and are placed by translation channels.
  EXPECT_THROW(body::buildBody(take.skeleton), core::InputError);
  body::BodyShape shape;
  shape.frame = take.motion.frameChannels(0);
  body::BodyReport report;
  const core::BodyMesh mesh = body::buildBody(take.skeleton, shape, &report);
  expectGoodMesh(mesh);
  // Built in its first frame (its offsets are in joint axes only its rotations stand upright),
  // knees and back a little bent. Its head joint sits on top of the neck with an end site of
  // zero length: the head is above it, its top 0.16 H up as the stature counts it (it was once
  // built 0.045 H above the joint, as above CMU's forehead end site, and sank into the chest).
  const double unit = take.skeleton.lengthUnit().metresPerUnit;
  const double height = meshHeight(mesh, unit);
  EXPECT_GT(height, 0.95 * report.statureMetres) << height;
  EXPECT_LT(height, 1.02 * report.statureMetres) << height;
  const int head = *core::landmarkJoint(take.skeleton, "head");
  float top = mesh.vertices[0].y();
  for (const auto& v : mesh.vertices) top = std::max(top, v.y());
  EXPECT_NEAR((top - mesh.restJoints[head].y()) * unit, 0.16 * report.statureMetres,
              0.02 * report.statureMetres);
  // The root on the floor below the hips carries no body: nothing is below the feet.
  const int toe = *core::landmarkJoint(take.skeleton, "left toe");
  float lowest = mesh.vertices[0].y();
  for (const auto& v : mesh.vertices) lowest = std::min(lowest, v.y());
  EXPECT_GT(lowest, mesh.restJoints[toe].y() -
                        0.05f / static_cast<float>(take.skeleton.lengthUnit().metresPerUnit));
}

// A two-bone chain bent 90° at its middle joint, one vertex weighted half to each bone.
struct Bend {
  core::BodyMesh body;
  std::vector<core::JointPose> poses;
};
Bend bentChain() {
  Bend b;
  b.body.parents = {-1, 0, 1};
  b.body.restJoints = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  // At the elbow, 0.2 above the bones.
  b.body.vertices = {{1, 0.2f, 0}};
  b.body.normals = {{0, 1, 0}};
  b.body.joints = {{0, 1, 0, 0}};
  b.body.weights = {{0.5f, 0.5f, 0, 0}};
  core::Trajectories bent(3, 1);
  bent.setPosition(0, 0, {0, 0, 0});
  bent.setPosition(1, 0, {1, 0, 0});
  bent.setPosition(2, 0, {1, 1, 0});  // the forearm turned up by 90°
  b.poses = core::posesFromPositions(b.body, bent, 0);
  return b;
}

TEST(Skinning, PosesReadFromPositionsAreTheRigidMotionOfTheBones) {
  const Bend b = bentChain();
  // Joint 0 keeps its bone along x; joint 1 turns it by 90° about z, about the elbow.
  EXPECT_LT(b.poses[0].rotation.angularDistance(Eigen::Quaternionf::Identity()), 1e-6);
  const Eigen::Quaternionf quarter(
      Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitZ()));
  EXPECT_LT(b.poses[1].rotation.angularDistance(quarter), 1e-6);
  const Eigen::Vector3f elbow(1, 0, 0);
  EXPECT_LT((b.poses[1].rotation * elbow + b.poses[1].translation - elbow).norm(), 1e-6);
}

TEST(Skinning, DualQuaternionsKeepABentJointsVolumeWhereLinearBlendingCollapsesIt) {
  const Bend b = bentChain();
  std::vector<Eigen::Vector3f> p(1), n(1);
  core::skin(b.body, b.poses, core::Skinning::DualQuaternion, p, n);
  const Eigen::Vector3f elbow(1, 0, 0);
  // Half the bend: 45° about the elbow, at the rest distance 0.2.
  EXPECT_NEAR((p[0] - elbow).norm(), 0.2, 1e-5);
  EXPECT_NEAR(n[0].norm(), 1, 1e-5);
  EXPECT_NEAR(n[0].x(), -std::sqrt(0.5), 1e-5);
  core::skin(b.body, b.poses, core::Skinning::Linear, p, n);
  // The average of the two rigid positions: 0.2 · cos 45° from the elbow.
  EXPECT_NEAR((p[0] - elbow).norm(), 0.2 * std::sqrt(0.5), 1e-5);
}

TEST(Skinning, ARigidMotionOfTheWholeSkeletonMovesTheBodyRigidly) {
  const core::io::Take take = core::io::readTake(demoWalk());
  const core::BodyMesh mesh = body::buildBody(take.skeleton);
  core::Trajectories rest(static_cast<int>(mesh.parents.size()), 1);
  const Eigen::Isometry3d motion = Eigen::Translation3d(3, -1, 2) *
                                   Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  for (int j = 0; j < rest.jointCount(); ++j)
    rest.setPosition(j, 0, motion * mesh.restJoints[j].cast<double>());
  const auto poses = core::posesFromPositions(mesh, rest, 0);
  std::vector<Eigen::Vector3f> p(mesh.vertexCount()), n(mesh.vertexCount());
  for (core::Skinning method : {core::Skinning::DualQuaternion, core::Skinning::Linear}) {
    core::skin(mesh, poses, method, p, n);
    double worst = 0;
    for (int v = 0; v < mesh.vertexCount(); ++v)
      worst =
          std::max(worst, (p[v].cast<double>() - motion * mesh.vertices[v].cast<double>()).norm());
    EXPECT_LT(worst, 1e-4 * core::standingStature(take.skeleton) /
                         take.skeleton.lengthUnit().metresPerUnit)
        << core::choiceName(method);
  }
}

// Distance from p to the segment a–b.
double toSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0;
  return (p - (a + t * ab)).norm();
}

// The largest distance of a vertex to its nearest bone, with the joints at `joints`.
double farthestFromBones(const std::vector<Eigen::Vector3f>& vertices,
                         const std::vector<int>& parents,
                         const std::vector<Eigen::Vector3d>& joints) {
  double worst = 0;
  for (const auto& v : vertices) {
    double nearest = 1e300;
    for (std::size_t j = 0; j < parents.size(); ++j)
      if (parents[j] >= 0)
        nearest = std::min(nearest, toSegment(v.cast<double>(), joints[parents[j]], joints[j]));
    worst = std::max(worst, nearest);
  }
  return worst;
}

TEST(SkinningRealData, ABodyFollowsItsBonesThroughA0205Punch) {
  TRAJEX_REQUIRE_REAL_DATA(dir);
  const core::io::Take take = core::io::readTake(dir + "/asf-amc/02/02_05.amc");
  const core::BodyMesh mesh = body::buildBody(take.skeleton);
  const core::Trajectories positions = core::jointPositions(take.skeleton, take.motion);
  std::vector<Eigen::Vector3d> joints(mesh.restJoints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) joints[j] = mesh.restJoints[j].cast<double>();
  const double rest = farthestFromBones(mesh.vertices, mesh.parents, joints);
  std::vector<Eigen::Vector3f> p(mesh.vertexCount()), n(mesh.vertexCount());
  double worstDual = 0, worstLinear = 0;
  for (int f = 0; f < positions.frameCount(); f += 10) {
    for (std::size_t j = 0; j < joints.size(); ++j)
      joints[j] = positions.position(static_cast<int>(j), f);
    const auto poses = core::posesFromPositions(mesh, positions, f);
    core::skin(mesh, poses, core::Skinning::DualQuaternion, p, n);
    worstDual =
        std::max(worstDual, std::abs(farthestFromBones(p, mesh.parents, joints) / rest - 1));
    core::skin(mesh, poses, core::Skinning::Linear, p, n);
    worstLinear =
        std::max(worstLinear, std::abs(farthestFromBones(p, mesh.parents, joints) / rest - 1));
  }
  std::printf(
      "farthest vertex from its bones, change from rest: dual quaternion %.3f, linear %.3f\n",
      worstDual, worstLinear);
  EXPECT_LT(worstDual, 0.10) << "linear blending: " << worstLinear;
}

}  // namespace
}  // namespace trajex
