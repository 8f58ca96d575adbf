#pragma once
// The penalty terms of the paper's eq. (10), as Ceres cost functors on camera
// poses (cam_from_world as one block: Eigen quaternion x y z w, then the
// translation; core/vo/reprojection_error.h's PoseManifold). The GPR
// origin of a pose is g = R^T (o - t), o the origin in the camera frame
// (T_cam_from_gpr's translation, metres).
//
// F (eq. 7), one per pair of consecutive frames:
//   r_F = (|g_k - g_(k-1)| - dl_k) / dl_k,   dl_k = (l_(j_k) - l_(j_(k-1))) / kappa from the sync
// (read at every evaluation, so a re-sync moves it; 0 where the cart stood,
// dl_k below 0.1 mm: no increment to match).
// G (eq. 9), one per pair of consecutive TSSMs p-1, p:
//   r_G = ((d_v(p) - d_v(p-1)) - dl_p) / dl_p,   dl_p = (l_(j_p) - l_(j_(p-1))) / kappa
// with d_v(p) - d_v(p-1) the GPR track's length from virtual pose p-1 to
// virtual pose p (eq. 8): the partial first segment, the whole segments,
// the partial last one, at the virtual poses' fixed fractions. kappa is the
// encoder's scale factor (1, or estimated when the plate size is used). A
// shift s may be added to r_G (the method of multipliers: beta (r_G + s)^2
// has its minimum where r_G = 0 once s has grown to the multiplier). The
// weights alpha and beta multiply the squared residuals through a scaled
// loss, so the continuation can raise them without rebuilding the problem.

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

namespace trisense::core {

template <typename T>
Eigen::Matrix<T, 3, 1> GprOriginOf(const T* pose, const Eigen::Vector3d& origin_in_cam) {
  const Eigen::Map<const Eigen::Quaternion<T>> q(pose);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(pose + 4);
  return q.conjugate() * (origin_in_cam.cast<T>() - t);
}

// A length that stays differentiable at zero.
template <typename T>
T SafeNorm(const Eigen::Matrix<T, 3, 1>& v) {
  return sqrt(v.squaredNorm() + T(1e-18));
}

class EncoderIncrementCost {
 public:
  static constexpr double kStanding = 1e-4;  // m: increments below this are a standing cart

  EncoderIncrementCost(const Eigen::Vector3d& origin_in_cam, const double* dl_m)
      : origin_(origin_in_cam), dl_(dl_m) {}

  template <typename T>
  bool operator()(const T* pose0, const T* pose1, const T* kappa, T* residual) const {
    if (*dl_ < kStanding) {
      residual[0] = T(0);
      return true;
    }
    const Eigen::Matrix<T, 3, 1> step = GprOriginOf(pose1, origin_) - GprOriginOf(pose0, origin_);
    const T dl = T(*dl_) / kappa[0];
    residual[0] = (SafeNorm(step) - dl) / dl;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& origin_in_cam, const double* dl_m) {
    return new ceres::AutoDiffCostFunction<EncoderIncrementCost, 1, 7, 7, 1>(
        new EncoderIncrementCost(origin_in_cam, dl_m));
  }

 private:
  Eigen::Vector3d origin_;
  const double* dl_;
};

// Parameter blocks: the poses of frames k_a .. k_b + 1, then kappa. The
// Jacobians are by hand (fusion_costs.cc): the track length is a sum over up
// to a hundred frames, and automatic differentiation of its 7 n + 1
// parameters, a few at a time, re-evaluates the whole sum for each few
// (5.3 ms for the Jacobians of seed 1's 11 G terms, against 0.02 ms).
class EdgeDistanceCost final : public ceres::CostFunction {
 public:
  // `frames` = k_b - k_a + 2 poses; `shift` (may be null: none) is read at
  // every evaluation.
  EdgeDistanceCost(const Eigen::Vector3d& origin_in_cam, int frames, double fraction_a,
                   double fraction_b, double dl_m, const double* shift = nullptr);

  bool Evaluate(double const* const* parameters, double* residual,
                double** jacobians) const override;

  static ceres::CostFunction* Create(const Eigen::Vector3d& origin_in_cam, int frames,
                                     double fraction_a, double fraction_b, double dl_m,
                                     const double* shift = nullptr) {
    return new EdgeDistanceCost(origin_in_cam, frames, fraction_a, fraction_b, dl_m, shift);
  }

 private:
  Eigen::Vector3d origin_;
  int frames_;
  double fraction_a_, fraction_b_;
  double dl_;
  const double* shift_;
};

// The between-frame term for frames the reprojections do not hold (an
// import's frames without observations: keyframe SLAM exports observations
// for keyframes only): the relative pose T_b_from_a = T_b T_a^-1 of two
// consecutive frames is kept near the one the track had before eq. (10),
//   r_R = 2 vec(q_meas^-1 q_ba) / sigma_rad          (3: the rotation)
//   r_d = (t_ba - |t_ba| u_meas) / (|t_meas| sigma_direction)  (3: the direction of travel)
//   r_l = (|t_ba| - |t_meas|) / (|t_meas| sigma_length)        (1: the step length, loose, so
//                                                              F and G still set the scale)
// with u_meas = t_meas / |t_meas|.
class RelativePoseCost {
 public:
  RelativePoseCost(const Eigen::Quaterniond& q_ba, const Eigen::Vector3d& t_ba, double sigma_rad,
                   double sigma_direction, double sigma_length)
      : q_(q_ba),
        t_(t_ba),
        length_(std::max(t_ba.norm(), 1e-9)),
        sigma_rad_(sigma_rad),
        sigma_direction_(sigma_direction),
        sigma_length_(sigma_length) {}

  template <typename T>
  bool operator()(const T* pose_a, const T* pose_b, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> a(pose_a), b(pose_b);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(pose_a + 4), pb(pose_b + 4);
    const Eigen::Quaternion<T> q_ba = b * a.conjugate();
    const Eigen::Matrix<T, 3, 1> t_ba = pb - q_ba * pa;
    const Eigen::Quaternion<T> dq = q_.cast<T>().conjugate() * q_ba;
    const T sign = dq.w() < T(0) ? T(-1) : T(1);  // the short way round
    for (int i = 0; i < 3; ++i) r[i] = T(2) * sign * dq.vec()[i] / T(sigma_rad_);
    const T length = SafeNorm(t_ba);
    const Eigen::Matrix<T, 3, 1> d =
        (t_ba - length * (t_ / length_).cast<T>()) / T(length_ * sigma_direction_);
    for (int i = 0; i < 3; ++i) r[3 + i] = d[i];
    r[6] = (length - T(length_)) / T(length_ * sigma_length_);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& q_ba, const Eigen::Vector3d& t_ba,
                                     double sigma_rad, double sigma_direction,
                                     double sigma_length) {
    return new ceres::AutoDiffCostFunction<RelativePoseCost, 7, 7, 7>(
        new RelativePoseCost(q_ba, t_ba, sigma_rad, sigma_direction, sigma_length));
  }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
  double length_;
  double sigma_rad_, sigma_direction_, sigma_length_;
};

// The plate size seen by the camera: two points of a plate's pattern (its
// checker's colour changes along one edge) lie a known distance apart:
//   r_S = (|X_a - X_b| - D) / D.
class PatternDistanceCost {
 public:
  explicit PatternDistanceCost(double distance_m) : distance_(distance_m) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> xa(a), xb(b);
    residual[0] = (SafeNorm<T>(xa - xb) - T(distance_)) / T(distance_);
    return true;
  }

  static ceres::CostFunction* Create(double distance_m) {
    return new ceres::AutoDiffCostFunction<PatternDistanceCost, 1, 3, 3>(
        new PatternDistanceCost(distance_m));
  }

 private:
  double distance_;
};

}  // namespace trisense::core
