#include "sim/trajectory/cart_motion.h"

#include <algorithm>
#include <cmath>

#include "core/io/check.h"
#include "sim/random/rng.h"

namespace trisense::sim {

core::Rigid3d RigGprFromCamera(const Scenario& scenario) {
  // Columns: camera x (image right) = -y_gpr, camera y (image down) = -x_gpr,
  // camera z (optical axis) = -z_gpr.
  Eigen::Matrix3d r0;
  r0 << 0, -1, 0,  //
      -1, 0, 0,    //
      0, 0, -1;
  const double pitch = scenario.camera.pitch_deg * M_PI / 180.0;
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d centre(-scenario.rig.gpr_offset_x_m, -scenario.rig.gpr_offset_y_m,
                               scenario.camera.height_m);
  return core::Rigid3d(Eigen::Matrix3d(tilt * r0), centre);
}

CartMotion::CartMotion(const Scenario& scenario)
    : surface_(scenario.deck, scenario.seed),
      path_(scenario.trajectory, scenario.seed, &surface_),
      gpr_from_camera_(RigGprFromCamera(scenario)) {
  const TrajectoryConfig& c = scenario.trajectory;
  Rng rng(scenario.seed, 1, Stream::kTrajectory);
  // Speed jitter: three sinusoids with periods of 1.5 to 6 s.
  double jitter_amp[3], jitter_period[3], jitter_phase[3];
  const double jitter_norm = std::sqrt(0.5 * (1.0 + 0.25 + 1.0 / 9.0));
  for (int i = 0; i < 3; ++i) {
    jitter_period[i] = rng.Uniform(1.5, 6.0);
    jitter_phase[i] = rng.Uniform(0.0, 2.0 * M_PI);
    jitter_amp[i] = c.speed_jitter / (1.0 + i) / jitter_norm;
  }
  const double tilt_rad = c.tilt_jitter_deg * M_PI / 180.0;
  const double tilt_norm = std::sqrt(0.5 * (1.0 + 0.25 + 1.0 / 9.0));
  for (int i = 0; i < 3; ++i) {
    roll_period_[i] = rng.Uniform(0.6, 3.0);
    roll_phase_[i] = rng.Uniform(0.0, 2.0 * M_PI);
    roll_amp_[i] = tilt_rad / (1.0 + i) / tilt_norm;
    pitch_period_[i] = rng.Uniform(0.6, 3.0);
    pitch_phase_[i] = rng.Uniform(0.0, 2.0 * M_PI);
    pitch_amp_[i] = tilt_rad / (1.0 + i) / tilt_norm;
  }

  // Integrate the speed. In turns the cart slows to turn_speed_factor; the
  // change is blended over 0.5 m of path so the speed stays smooth.
  const double blend_m = 0.5;
  const auto turn_weight = [&](double s) {
    double w = 0.0;
    for (const auto& [a, b] : path_.pass_intervals()) {
      if (s >= a && s <= b) {
        const double edge = std::min(s - a, b - s);
        if (edge >= blend_m) return 0.0;
        w = std::max(w, 1.0 - edge / blend_m);
        return w;
      }
    }
    return 1.0;
  };
  const double length = path_.length_m();
  double s = 0.0;
  double t = 0.0;
  s_at_step_.push_back(0.0);
  while (s < length) {
    double jitter = 0.0;
    for (int i = 0; i < 3; ++i)
      jitter += jitter_amp[i] * std::sin(2.0 * M_PI * t / jitter_period[i] + jitter_phase[i]);
    const double start = std::min(1.0, 0.5 + 0.5 * t / 1.0);  // half speed at t = 0, full after 1 s
    const double turn = 1.0 - (1.0 - c.turn_speed_factor) * turn_weight(s);
    const double v = std::max(0.05 * c.speed_mps, c.speed_mps * start * turn * (1.0 + jitter));
    s = std::min(length, s + v * dt_s_);
    t += dt_s_;
    s_at_step_.push_back(s);
    TS_CHECK(s_at_step_.size() < 100'000'000) << "trajectory too long";
  }
  duration_s_ = t;
}

double CartMotion::PathLengthAt(double t_s) const {
  if (t_s <= 0.0) return 0.0;
  const double f = t_s / dt_s_;
  const auto i = static_cast<size_t>(f);
  if (i + 1 >= s_at_step_.size()) return s_at_step_.back();
  const double a = f - static_cast<double>(i);
  return s_at_step_[i] + a * (s_at_step_[i + 1] - s_at_step_[i]);
}

double CartMotion::TimeAtPathLength(double s_m) const {
  if (s_m <= 0.0) return 0.0;
  if (s_m >= s_at_step_.back()) return duration_s_;
  const auto it = std::lower_bound(s_at_step_.begin(), s_at_step_.end(), s_m);
  const size_t i = static_cast<size_t>(it - s_at_step_.begin());
  const double s0 = s_at_step_[i - 1];
  const double s1 = s_at_step_[i];
  const double a = (s_m - s0) / std::max(1e-15, s1 - s0);
  return (static_cast<double>(i - 1) + a) * dt_s_;
}

core::Rigid3d CartMotion::DeckFromGpr(double t_s) const {
  const PathPoint p = path_.At(PathLengthAt(t_s));
  double roll = 0.0;
  double pitch = 0.0;
  for (int i = 0; i < 3; ++i) {
    roll += roll_amp_[i] * std::sin(2.0 * M_PI * t_s / roll_period_[i] + roll_phase_[i]);
    pitch += pitch_amp_[i] * std::sin(2.0 * M_PI * t_s / pitch_period_[i] + pitch_phase_[i]);
  }
  const Eigen::Quaterniond wobble = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  if (surface_.flat()) {
    const Eigen::Quaterniond q =
        Eigen::AngleAxisd(p.heading_rad, Eigen::Vector3d::UnitZ()) * wobble;
    return core::Rigid3d(q, Eigen::Vector3d(p.x_m, p.y_m, 0.0));
  }
  // On a deck that is not flat the cart takes the plane of its wheels: the
  // surface's rise over its wheelbase and track around the GPR origin (so a
  // crown line under it tilts it by the mean of the two sides).
  constexpr double kHalfWheelbaseM = 0.3, kHalfTrackM = 0.25;
  const Eigen::Vector2d xy(p.x_m, p.y_m);
  const Eigen::Vector2d f(std::cos(p.heading_rad), std::sin(p.heading_rad)), l(-f.y(), f.x());
  const auto z = [&](const Eigen::Vector2d& q) { return surface_.Height(q.x(), q.y()); };
  const Eigen::Vector3d along(2 * kHalfWheelbaseM * f.x(), 2 * kHalfWheelbaseM * f.y(),
                              z(xy + kHalfWheelbaseM * f) - z(xy - kHalfWheelbaseM * f));
  const Eigen::Vector3d across(2 * kHalfTrackM * l.x(), 2 * kHalfTrackM * l.y(),
                               z(xy + kHalfTrackM * l) - z(xy - kHalfTrackM * l));
  Eigen::Matrix3d r;
  r.col(0) = along.normalized();
  r.col(2) = r.col(0).cross(across).normalized();
  r.col(1) = r.col(2).cross(r.col(0));
  return core::Rigid3d(Eigen::Quaterniond(r) * wobble,
                       Eigen::Vector3d(p.x_m, p.y_m, surface_.Height(p.x_m, p.y_m)));
}

}  // namespace trisense::sim
