#include "core/plans/plan_frame.h"

#include <Eigen/Eigenvalues>

namespace trisense::core {

Expected<PlanFrame> PlanFrameOf(const std::vector<FusedScan>& scans) {
  std::vector<Eigen::Vector3d> at;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (const FusedScan& s : scans) {
    if (!s.scan.posed) continue;
    at.push_back(s.scan.world_from_gpr.translation);
    up += s.scan.world_from_gpr.rotation * Eigen::Vector3d::UnitZ();
  }
  if (at.size() < 2 || up.norm() < 1e-9)
    return Status::Error("fewer than two posed GPR scans: no plan frame");
  up.normalize();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : at) mean += p / static_cast<double>(at.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : at) {
    const Eigen::Vector3d d = (p - mean) - (p - mean).dot(up) * up;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d x = eig.eigenvectors().col(2);
  x = (x - x.dot(up) * up).normalized();
  // The first pass runs towards +x: the first scans' direction of travel.
  const size_t n = std::min<size_t>(at.size() - 1, 200);
  if (x.dot(at[n] - at[0]) < 0.0) x = -x;
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = up.transpose();
  PlanFrame f;
  f.plan_from_world = Rigid3d(Eigen::Quaterniond(r), -(r * at.front()));
  f.world_from_plan = f.plan_from_world.Inverse();
  return f;
}

}  // namespace trisense::core
