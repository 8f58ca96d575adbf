// F, G and the pattern distance of eq. (10) against hand-computed values,
// G's track length against eq. (8) as virtual_poses computes it, and the
// residuals' derivatives against numeric differentiation.
#include "core/optimize/fusion_costs.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>

#include "core/virtual_poses/virtual_poses.h"
#include "core/vo/reprojection_error.h"

namespace trisense::core {
namespace {

using Eigen::Vector3d;

using Pose = std::array<double, 7>;  // qx qy qz qw tx ty tz

Pose MakePose(const Eigen::Quaterniond& q, const Vector3d& t) {
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

double Evaluate(const ceres::CostFunction& cost, const std::vector<const double*>& blocks) {
  double r = 0.0;
  EXPECT_TRUE(cost.Evaluate(blocks.data(), &r, nullptr));
  return r;
}

TEST(EncoderIncrementCost, HandComputedTranslation) {
  // Origin 1 m along the optical axis; cam_from_world translations 0 and
  // (-3, -4, 0): the origins (0, 0, 1) and (3, 4, 1) are 5 apart.
  const Vector3d origin(0, 0, 1);
  const Pose a = MakePose(Eigen::Quaterniond::Identity(), {0, 0, 0});
  const Pose b = MakePose(Eigen::Quaterniond::Identity(), {-3, -4, 0});
  const double dl = 4.0;
  std::unique_ptr<ceres::CostFunction> cost(EncoderIncrementCost::Create(origin, &dl));
  double kappa = 1.0;
  EXPECT_NEAR(Evaluate(*cost, {a.data(), b.data(), &kappa}), (5.0 - 4.0) / 4.0, 1e-12);
  // An encoder that over-counts by 25 %: 4 m read are 3.2 m travelled.
  kappa = 1.25;
  EXPECT_NEAR(Evaluate(*cost, {a.data(), b.data(), &kappa}), (5.0 - 3.2) / 3.2, 1e-12);
}

TEST(EncoderIncrementCost, HandComputedRotation) {
  // Origin along the camera's x; a quarter turn about z carries it from
  // (1, 0, 0) to (0, -1, 0) in the world (g = R^T o): sqrt(2) apart.
  const Vector3d origin(1, 0, 0);
  const Pose a = MakePose(Eigen::Quaterniond::Identity(), {0, 0, 0});
  const Pose b =
      MakePose(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ())), {0, 0, 0});
  const double dl = 1.0;
  std::unique_ptr<ceres::CostFunction> cost(EncoderIncrementCost::Create(origin, &dl));
  double kappa = 1.0;
  EXPECT_NEAR(Evaluate(*cost, {a.data(), b.data(), &kappa}), std::sqrt(2.0) - 1.0, 1e-12);
}

// Origins g = -t (origin at the camera centre, identity rotations).
std::vector<Pose> PosesThrough(const std::vector<Vector3d>& g) {
  std::vector<Pose> poses;
  for (const Vector3d& x : g) poses.push_back(MakePose(Eigen::Quaterniond::Identity(), -x));
  return poses;
}

double EdgeResidual(const std::vector<Pose>& poses, double alpha_a, double alpha_b, double dl,
                    double kappa) {
  std::unique_ptr<ceres::CostFunction> cost(EdgeDistanceCost::Create(
      Vector3d::Zero(), static_cast<int>(poses.size()), alpha_a, alpha_b, dl));
  std::vector<const double*> blocks;
  for (const Pose& p : poses) blocks.push_back(p.data());
  blocks.push_back(&kappa);
  return Evaluate(*cost, blocks);
}

TEST(EdgeDistanceCost, HandComputed) {
  // Virtual poses half-way along (0,0,0)-(1,0,0) and a quarter along
  // (1,0,0)-(1,2,0): 0.5 + 0.5 = 1.0 between them.
  const std::vector<Pose> three = PosesThrough({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}});
  EXPECT_NEAR(EdgeResidual(three, 0.5, 0.25, 0.8, 1.0), (1.0 - 0.8) / 0.8, 1e-12);
  // Both in one segment: from a quarter to three quarters of a unit step.
  const std::vector<Pose> two = PosesThrough({{0, 0, 0}, {1, 0, 0}});
  EXPECT_NEAR(EdgeResidual(two, 0.25, 0.75, 0.5, 1.0), 0.0, 1e-9);
  // A whole segment between: 0.5 + 2 + 0.5.
  const std::vector<Pose> four = PosesThrough({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {1, 2, 2}});
  EXPECT_NEAR(EdgeResidual(four, 0.5, 0.25, 2.0, 1.0), (3.0 - 2.0) / 2.0, 1e-12);
  // kappa = 1.5: 3 m read are 2 m travelled.
  EXPECT_NEAR(EdgeResidual(four, 0.5, 0.25, 3.0, 1.5), (3.0 - 2.0) / 2.0, 1e-12);
}

TEST(EdgeDistanceCost, AgreesWithTheTrackLengthOfEq8) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int frames = 2; frames <= 7; ++frames) {
    std::vector<Vector3d> g;
    for (int i = 0; i < frames; ++i) g.push_back({n(rng), n(rng), n(rng)});
    const double a = u(rng), b = frames == 2 ? a + (1 - a) * u(rng) : u(rng);
    const double length = TrackLength(g, 0, a, frames - 2, b);
    EXPECT_NEAR(EdgeResidual(PosesThrough(g), a, b, 2.0, 1.0), (length - 2.0) / 2.0, 1e-9)
        << frames << " frames";
  }
}

TEST(PatternDistanceCost, HandComputed) {
  const double a[3] = {0, 0, 0}, b[3] = {0.3, 0.4, 0};
  std::unique_ptr<ceres::CostFunction> cost(PatternDistanceCost::Create(0.4));
  EXPECT_NEAR(Evaluate(*cost, {a, b}), (0.5 - 0.4) / 0.4, 1e-12);
}

// F's Jacobians are automatic, G's by hand; the bound is the numeric side's:
// Ridders' extrapolation comes within about 1e-6 (relative) of these curved
// norms.
TEST(FusionCosts, JacobiansMatchNumericDifferentiation) {
  const Eigen::Quaterniond qa = Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3).normalized();
  const Eigen::Quaterniond qb = Eigen::Quaterniond(0.8, -0.1, 0.25, 0.2).normalized();
  const Pose a = MakePose(qa, {0.1, -0.2, 1.1}), b = MakePose(qb, {0.4, 0.1, 1.0});
  const Vector3d origin(0.03, 0.01, 1.2);
  double kappa = 1.02;
  const PoseManifold pose;
  const ceres::NumericDiffOptions numeric;
  ceres::GradientChecker::ProbeResults result;

  const double dl = 0.5;
  std::unique_ptr<ceres::CostFunction> f(EncoderIncrementCost::Create(origin, &dl));
  const std::vector<const ceres::Manifold*> f_manifolds = {&pose, &pose, nullptr};
  const std::vector<const double*> f_blocks = {a.data(), b.data(), &kappa};
  EXPECT_TRUE(
      ceres::GradientChecker(f.get(), &f_manifolds, numeric).Probe(f_blocks.data(), 1e-6, &result))
      << result.error_log;

  // G by hand: both virtual poses in one segment (2 frames), a first and a
  // last segment (3), and whole segments between them (5).
  const std::vector<Pose> track = {a, b, MakePose(qa, {0.9, 0.3, 1.05}),
                                   MakePose(qb, {1.3, 0.2, 0.95}), MakePose(qa, {1.8, 0.4, 1.0})};
  for (int frames : {2, 3, 5}) {
    double shift = 0.01;
    std::unique_ptr<ceres::CostFunction> g(
        EdgeDistanceCost::Create(origin, frames, 0.3, 0.6, 0.9, &shift));
    std::vector<const ceres::Manifold*> g_manifolds(frames, &pose);
    g_manifolds.push_back(nullptr);
    std::vector<const double*> g_blocks;
    for (int i = 0; i < frames; ++i) g_blocks.push_back(track[i].data());
    g_blocks.push_back(&kappa);
    EXPECT_TRUE(ceres::GradientChecker(g.get(), &g_manifolds, numeric)
                    .Probe(g_blocks.data(), 1e-6, &result))
        << frames << " frames: " << result.error_log;
  }
}

}  // namespace
}  // namespace trisense::core
