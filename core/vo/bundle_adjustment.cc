#include "core/vo/bundle_adjustment.h"

#include <ceres/ceres.h>

#include <chrono>
#include <map>

#include "core/vo/reprojection_error.h"

namespace trisense::core {

namespace {

// Keyframes (free and fixed) up to which the reduced system is solved dense.
constexpr size_t kDenseSchurMaxKeyframes = 64;

}  // namespace

BundleAdjustmentSummary BundleAdjust(Map& map, const CameraModel& camera, const std::set<int>& free,
                                     const BundleAdjustmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BundleAdjustmentSummary summary;
  // Poses as raw blocks: quaternion (x y z w) then translation, one block a keyframe.
  struct PoseBlock {
    double qt[7];
  };
  std::map<int, PoseBlock> poses;
  std::set<int> points;
  for (int kf : free) {
    for (int id : map.keyframes()[kf].point_of) {
      if (id >= 0 && !map.points()[id].bad) points.insert(id);
    }
  }
  if (points.empty()) return summary;
  std::map<int, Eigen::Vector3d> xyz;
  for (int id : points) xyz[id] = map.points()[id].xyz;

  ceres::Problem problem;
  ceres::LossFunction* loss = new ceres::HuberLoss(std::sqrt(kChi2Of2Dof95));
  struct Residual {
    int kf, kp, point;
  };
  std::vector<Residual> residuals;
  for (int id : points) {
    for (const Observation& o : map.points()[id].observations) {
      // Keyframes outside the window that see its points enter fixed: they hold it in place.
      auto [it, inserted] = poses.try_emplace(o.keyframe);
      if (inserted) {
        const Rigid3d& p = map.keyframes()[o.keyframe].cam_from_world;
        std::copy(p.rotation.coeffs().data(), p.rotation.coeffs().data() + 4, it->second.qt);
        std::copy(p.translation.data(), p.translation.data() + 3, it->second.qt + 4);
      }
      const Features& f = map.keyframes()[o.keyframe].features;
      problem.AddResidualBlock(ReprojectionError::Create(f.normalized[o.keypoint], camera.fx,
                                                         camera.fy, f.SigmaPx(o.keypoint)),
                               loss, it->second.qt, xyz[id].data());
      residuals.push_back({o.keyframe, o.keypoint, id});
    }
  }
  for (auto& [kf, block] : poses) {
    problem.SetManifold(block.qt, new PoseManifold);
    if (!free.count(kf)) {
      problem.SetParameterBlockConstant(block.qt);
    } else {
      ++summary.keyframes;
    }
  }
  ceres::Solver::Options so;
  // A local window's reduced camera system is a few hundred unknowns: a dense
  // Cholesky of it costs less than the sparse one's set-up. The whole map's
  // (global BA) is banded and large: sparse.
  so.linear_solver_type =
      poses.size() <= kDenseSchurMaxKeyframes ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  summary.points = static_cast<int>(points.size());
  summary.residuals = static_cast<int>(residuals.size());
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;

  for (auto& [kf, block] : poses) {
    if (!free.count(kf)) continue;
    map.keyframes()[kf].cam_from_world =
        Rigid3d(Eigen::Quaterniond(block.qt[3], block.qt[0], block.qt[1], block.qt[2]),
                Eigen::Vector3d(block.qt[4], block.qt[5], block.qt[6]));
  }
  for (int id : points) map.points()[id].xyz = xyz[id];
  if (options.remove_outliers) {
    for (const Residual& r : residuals) {
      MapPoint& p = map.points()[r.point];
      if (p.bad) continue;
      const Keyframe& k = map.keyframes()[r.kf];
      const Eigen::Vector3d c = k.cam_from_world * p.xyz;
      const Eigen::Vector2d& n = k.features.normalized[r.kp];
      if (ReprojectionChi2(c, n, camera.fx, camera.fy, k.features.SigmaPx(r.kp)) > kChi2Of2Dof95) {
        map.RemoveObservation(r.point, r.kf, r.kp);
        ++summary.outliers_removed;
      }
    }
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace trisense::core
