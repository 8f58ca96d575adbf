#include "core/vo/bundle_adjustment.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <vector>

#include "core/vo/reprojection_error.h"

namespace trisense::core {

namespace {

// Keyframes (free and fixed) up to which the reduced system is solved dense.
constexpr size_t kDenseSchurMaxKeyframes = 64;

// The window's good points, in id order.
std::vector<int> WindowPoints(const Map& map, const std::set<int>& free) {
  std::vector<int> points;
  for (int kf : free) {
    for (int id : map.keyframes()[kf].point_of) {
      if (id >= 0 && !map.points()[id].bad) points.push_back(id);
    }
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

// The keyframes that see those points, in id order, and their observations' count.
std::vector<int> WindowKeyframes(const Map& map, const std::vector<int>& points,
                                 size_t* observations) {
  std::vector<int> keyframes;
  *observations = 0;
  for (int id : points) {
    for (const Observation& o : map.points()[id].observations) keyframes.push_back(o.keyframe);
    *observations += map.points()[id].observations.size();
  }
  std::sort(keyframes.begin(), keyframes.end());
  keyframes.erase(std::unique(keyframes.begin(), keyframes.end()), keyframes.end());
  return keyframes;
}

struct Residual {
  int kf, kp, point;
};

// Poses as raw blocks: quaternion (x y z w) then translation, one block a keyframe.
struct PoseBlock {
  double qt[7];
};
std::vector<PoseBlock> PoseBlocks(const Map& map, const std::vector<int>& keyframes) {
  std::vector<PoseBlock> poses(keyframes.size());
  for (size_t i = 0; i < keyframes.size(); ++i) {
    const Rigid3d& p = map.keyframes()[keyframes[i]].cam_from_world;
    std::copy(p.rotation.coeffs().data(), p.rotation.coeffs().data() + 4, poses[i].qt);
    std::copy(p.translation.data(), p.translation.data() + 3, poses[i].qt + 4);
  }
  return poses;
}

// Observations beyond the 95 % chi-square of their keypoint's sigma, after
// the solve, leave the map.
int RemoveOutliers(Map& map, const CameraModel& camera, const std::vector<Residual>& residuals) {
  int removed = 0;
  for (const Residual& r : residuals) {
    MapPoint& p = map.points()[r.point];
    if (p.bad) continue;
    const Keyframe& k = map.keyframes()[r.kf];
    const Eigen::Vector3d c = k.cam_from_world * p.xyz;
    const Eigen::Vector2d& n = k.features.normalized[r.kp];
    if (ReprojectionChi2(c, n, camera.fx, camera.fy, k.features.SigmaPx(r.kp)) > kChi2Of2Dof95) {
      map.RemoveObservation(r.point, r.kf, r.kp);
      ++removed;
    }
  }
  return removed;
}

}  // namespace

BundleAdjustmentSummary BundleAdjust(Map& map, const CameraModel& camera, const std::set<int>& free,
                                     const BundleAdjustmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BundleAdjustmentSummary summary;
  // The window's good points, in id order, and the keyframes that see them.
  const std::vector<int> points = WindowPoints(map, free);
  if (points.empty()) return summary;
  size_t observations = 0;
  const std::vector<int> keyframes = WindowKeyframes(map, points, &observations);
  const auto block_of = [&](int kf) {
    return static_cast<size_t>(std::lower_bound(keyframes.begin(), keyframes.end(), kf) -
                               keyframes.begin());
  };
  std::vector<PoseBlock> poses = PoseBlocks(map, keyframes);
  std::vector<Eigen::Vector3d> xyz;
  xyz.reserve(points.size());
  for (int id : points) xyz.push_back(map.points()[id].xyz);

  // The costs, loss and manifold outlive the problem, which only borrows them.
  std::deque<ReprojectionError> costs;  // not movable: a deque keeps them in place
  ceres::HuberLoss loss(std::sqrt(kChi2Of2Dof95));
  PoseManifold manifold;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<Residual> residuals;
  residuals.reserve(observations);
  for (size_t i = 0; i < points.size(); ++i) {
    for (const Observation& o : map.points()[points[i]].observations) {
      // Keyframes outside the window that see its points enter fixed: they hold it in place.
      const Features& f = map.keyframes()[o.keyframe].features;
      costs.emplace_back(f.normalized[o.keypoint], camera.fx, camera.fy, f.SigmaPx(o.keypoint));
      problem.AddResidualBlock(&costs.back(), &loss, poses[block_of(o.keyframe)].qt, xyz[i].data());
      residuals.push_back({o.keyframe, o.keypoint, points[i]});
    }
  }
  for (size_t i = 0; i < keyframes.size(); ++i) {
    problem.SetManifold(poses[i].qt, &manifold);
    if (!free.count(keyframes[i])) {
      problem.SetParameterBlockConstant(poses[i].qt);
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

  for (size_t i = 0; i < keyframes.size(); ++i) {
    if (!free.count(keyframes[i])) continue;
    const double* qt = poses[i].qt;
    map.keyframes()[keyframes[i]].cam_from_world = Rigid3d(
        Eigen::Quaterniond(qt[3], qt[0], qt[1], qt[2]), Eigen::Vector3d(qt[4], qt[5], qt[6]));
  }
  for (size_t i = 0; i < points.size(); ++i) map.points()[points[i]].xyz = xyz[i];
  if (options.remove_outliers) summary.outliers_removed = RemoveOutliers(map, camera, residuals);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace trisense::core
