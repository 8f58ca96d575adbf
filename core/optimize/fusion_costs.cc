#include "core/optimize/fusion_costs.h"

#include "core/geometry/rigid3.h"

namespace trisense::core {

namespace {

// d g / d pose (3 x 7) of g = GprOriginOf(pose, o), differentiating the
// formula Eigen rotates by (Quaternion::_transformVector, here for the
// conjugate c = -q.vec, w = q.w, v = o - t):
//   g = v + 2 w a + 2 c x a,  a = c x v,
// so, as automatic differentiation would, for any quaternion, unit or not.
Eigen::Matrix<double, 3, 7> GprOriginJacobian(const double* pose, const Eigen::Vector3d& o) {
  const Eigen::Vector3d c = -Eigen::Map<const Eigen::Vector3d>(pose);
  const double w = pose[3];
  const Eigen::Vector3d v = o - Eigen::Map<const Eigen::Vector3d>(pose + 4);
  const Eigen::Vector3d a = c.cross(v);
  const Eigen::Matrix3d hat_c = Skew(c), hat_v = Skew(v);
  Eigen::Matrix<double, 3, 7> j;
  // d g / d q.vec = -d g / d c.
  j.leftCols<3>() = 2.0 * (w * hat_v + Skew(a) + hat_c * hat_v);
  j.col(3) = 2.0 * a;
  // d g / d t = -d g / d v.
  j.rightCols<3>() = -(Eigen::Matrix3d::Identity() + 2.0 * w * hat_c + 2.0 * hat_c * hat_c);
  return j;
}

}  // namespace

EdgeDistanceCost::EdgeDistanceCost(const Eigen::Vector3d& origin_in_cam, int frames,
                                   double fraction_a, double fraction_b, double dl_m,
                                   const double* shift)
    : origin_(origin_in_cam),
      frames_(frames),
      fraction_a_(fraction_a),
      fraction_b_(fraction_b),
      dl_(dl_m),
      shift_(shift) {
  mutable_parameter_block_sizes()->assign(frames, 7);
  mutable_parameter_block_sizes()->push_back(1);
  set_num_residuals(1);
}

bool EdgeDistanceCost::Evaluate(double const* const* p, double* residual,
                                double** jacobians) const {
  const int n = frames_;
  std::vector<Eigen::Vector3d> g(n);
  for (int i = 0; i < n; ++i) g[i] = GprOriginOf(p[i], origin_);
  const double kappa = p[n][0];
  // Frames k_a .. k_b + 1: the virtual pose p-1 lies between g[0] and g[1],
  // the virtual pose p between g[n-2] and g[n-1]. The track is a chain of
  // segments, each from one end to the next; an end is a frame's origin or a
  // virtual pose, and d length / d end is the sum of the unit vectors of the
  // segments that end there (+ at a segment's head, - at its tail).
  const double fa = fraction_a_, fb = fraction_b_;
  const Eigen::Vector3d va = g[0] + fa * (g[1] - g[0]);
  const Eigen::Vector3d vb = g[n - 2] + fb * (g[n - 1] - g[n - 2]);
  std::vector<Eigen::Vector3d> d_length(n, Eigen::Vector3d::Zero());
  Eigen::Vector3d d_va = Eigen::Vector3d::Zero(), d_vb = Eigen::Vector3d::Zero();
  double length = 0.0;
  const auto segment = [&length](const Eigen::Vector3d& tail, const Eigen::Vector3d& head,
                                 Eigen::Vector3d& d_tail, Eigen::Vector3d& d_head) {
    const double norm = SafeNorm<double>(head - tail);
    length += norm;
    const Eigen::Vector3d u = (head - tail) / norm;
    d_head += u;
    d_tail -= u;
  };
  if (n == 2) {
    segment(va, vb, d_va, d_vb);
  } else {
    segment(va, g[1], d_va, d_length[1]);
    for (int i = 1; i + 2 < n; ++i) segment(g[i], g[i + 1], d_length[i], d_length[i + 1]);
    segment(g[n - 2], vb, d_length[n - 2], d_vb);
  }
  const double dl = dl_ / kappa;
  residual[0] = (length - dl) / dl + (shift_ ? *shift_ : 0.0);
  if (!jacobians) return true;
  // The virtual poses' share of their frames.
  d_length[0] += (1.0 - fa) * d_va;
  d_length[1] += fa * d_va;
  d_length[n - 2] += (1.0 - fb) * d_vb;
  d_length[n - 1] += fb * d_vb;
  // r = kappa length / dl_m - 1 + shift.
  const double d_r_d_length = kappa / dl_;
  for (int i = 0; i < n; ++i) {
    if (!jacobians[i]) continue;
    Eigen::Map<Eigen::Matrix<double, 1, 7>> j(jacobians[i]);
    j = d_r_d_length * d_length[i].transpose() * GprOriginJacobian(p[i], origin_);
  }
  if (jacobians[n]) jacobians[n][0] = length / dl_;
  return true;
}

}  // namespace trisense::core
