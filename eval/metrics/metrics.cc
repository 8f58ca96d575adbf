#include "eval/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

#include "core/geometry/alignment.h"
#include "core/geometry/rigid3.h"
#include "core/io/content_hash.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"
#include "eval/json_file/json_file.h"
#include "eval/metrics/map_metrics.h"
#include "eval/stats/quantile.h"
#include "eval/stats/summary_json.h"
#include "trisense_version.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

constexpr double kPairingToleranceM =
    0.05;  // fused and true TSSM encoder readings closer than this pair up

struct TrueTssm {
  int p;
  double l_m;
  Eigen::Vector3d xyz;
  double t_s;
};

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f s", t);
  return buf;
}

// Why the fusion has no TSSM at a true crossing at time t_s, when the cause
// is a missing camera pose there (a late start or a gap in the trajectory);
// empty otherwise. `frame_index` and `t` are the posed frames' dataset
// indices and timestamps.
std::string NoPoseAt(const std::string& edge, double t_s, const std::vector<int>& frame_index,
                     const std::vector<double>& t) {
  const std::string head =
      "no camera pose at the first pass's " + edge + " (t = " + Seconds(t_s) + "): ";
  if (frame_index.empty() || frame_index.size() != t.size()) return "";
  if (t_s < t.front())
    return head + "the trajectory starts at frame " + std::to_string(frame_index.front()) +
           " (t = " + Seconds(t.front()) + ")";
  if (t_s > t.back())
    return head + "the trajectory ends at frame " + std::to_string(frame_index.back()) +
           " (t = " + Seconds(t.back()) + ")";
  for (size_t k = 1; k < t.size(); ++k) {
    if (t_s >= t[k - 1] && t_s <= t[k] && frame_index[k] - frame_index[k - 1] > 1)
      return head + "the trajectory has no pose from frame " +
             std::to_string(frame_index[k - 1] + 1) + " to frame " +
             std::to_string(frame_index[k] - 1) + " (t = " + Seconds(t[k - 1]) + " to " +
             Seconds(t[k]) + ")";
  }
  return "";
}

// True and fused TSSMs paired one to one by encoder reading: the closest
// pairs (within tolerance) first, so one fused TSSM never stands for two
// true crossings.
std::map<int, Eigen::Vector3d> Pair(const std::vector<TrueTssm>& truth, const json& fused_tssms) {
  struct Candidate {
    double dl;
    size_t t, f;
  };
  std::vector<Candidate> candidates;
  for (size_t t = 0; t < truth.size(); ++t) {
    for (size_t f = 0; f < fused_tssms.size(); ++f) {
      const double dl = std::abs(fused_tssms[f]["l_m"].get<double>() - truth[t].l_m);
      if (dl < kPairingToleranceM) candidates.push_back({dl, t, f});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.dl < b.dl; });
  std::vector<bool> true_used(truth.size(), false), fused_used(fused_tssms.size(), false);
  std::map<int, Eigen::Vector3d> out;
  for (const Candidate& c : candidates) {
    if (true_used[c.t] || fused_used[c.f]) continue;
    true_used[c.t] = fused_used[c.f] = true;
    const auto g = fused_tssms[c.f]["gpr_m"].get<std::vector<double>>();
    out[truth[c.t].p] = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  return out;
}

// A trajectory's pose at time t (slerp between the poses around it);
// nullopt outside them.
std::optional<core::Rigid3d> PoseAt(const std::vector<core::StampedPose>& poses, double t) {
  const auto after =
      std::lower_bound(poses.begin(), poses.end(), t,
                       [](const core::StampedPose& p, double time) { return p.t_s < time; });
  if (after == poses.end()) return std::nullopt;
  if (after->t_s == t) return after->world_from_sensor;
  if (after == poses.begin()) return std::nullopt;
  const auto before = after - 1;
  const double fraction = (t - before->t_s) / (after->t_s - before->t_s);
  return core::Interpolate(before->world_from_sensor, after->world_from_sensor, fraction);
}

// D_from_W anchored on one moment alone, the first fused TSSM's time: the
// fused camera pose then onto the true one. Nothing is fitted, so a rigid
// error (a calibration offset of T_cam_from_gpr) stays in what it maps.
std::optional<core::Rigid3d> AnchorAt(const std::vector<core::StampedPose>& fused,
                                      const std::vector<core::StampedPose>& truth, double t_s) {
  const std::optional<core::Rigid3d> w_from_cam = PoseAt(fused, t_s);
  const std::optional<core::Rigid3d> d_from_cam = PoseAt(truth, t_s);
  if (!w_from_cam || !d_from_cam) return std::nullopt;
  return *d_from_cam * w_from_cam->Inverse();
}

}  // namespace

void MatchCentres(const std::vector<core::StampedPose>& estimate,
                  const std::vector<core::StampedPose>& truth, std::vector<Eigen::Vector3d>* a,
                  std::vector<Eigen::Vector3d>* b) {
  std::map<long long, Eigen::Vector3d> true_centre;
  for (const core::StampedPose& p : truth)
    true_centre[std::llround(p.t_s * 1e6)] = p.world_from_sensor.translation;
  for (const core::StampedPose& p : estimate) {
    const auto it = true_centre.find(std::llround(p.t_s * 1e6));
    if (it == true_centre.end()) continue;
    a->push_back(p.world_from_sensor.translation);
    b->push_back(it->second);
  }
}

core::Status MatchScans(const fs::path& fused_dir, const fs::path& truth_dir,
                        std::vector<Eigen::Vector3d>* a, std::vector<Eigen::Vector3d>* b,
                        std::vector<Eigen::Vector3d>* unposed_a,
                        std::vector<Eigen::Vector3d>* unposed_b, std::vector<double>* sigma) {
  Expected<core::CsvTable> fscans =
      core::CsvTable::Read(fused_dir / "gpr_scans.csv", {"j", "x_m", "y_m", "z_m"});
  if (!fscans.ok()) return fscans.status();
  Expected<core::CsvTable> tscans =
      core::CsvTable::Read(truth_dir / "gpr_scans.csv", {"j", "x_m", "y_m", "z_m"});
  if (!tscans.ok()) return tscans.status();
  const bool marked = fscans->Column("posed") >= 0;
  const bool has_sigma = sigma && fscans->Column("sigma_m") >= 0;
  const size_t n = std::min(fscans->rows(), tscans->rows());
  for (size_t r = 0; r < n; ++r) {
    bool posed = true;
    if (marked) {
      Expected<long long> p = fscans->Integer(r, "posed");
      if (!p.ok()) return p.status();
      posed = *p != 0;
    }
    const Eigen::Vector3d fa(*fscans->Double(r, "x_m"), *fscans->Double(r, "y_m"),
                             *fscans->Double(r, "z_m"));
    const Eigen::Vector3d tb(*tscans->Double(r, "x_m"), *tscans->Double(r, "y_m"),
                             *tscans->Double(r, "z_m"));
    if (posed) {
      a->push_back(fa);
      b->push_back(tb);
      if (has_sigma) {
        Expected<double> sd = fscans->Double(r, "sigma_m");
        if (!sd.ok()) return sd.status();
        sigma->push_back(*sd);
      }
    } else if (unposed_a && unposed_b) {
      unposed_a->push_back(fa);
      unposed_b->push_back(tb);
    }
  }
  return core::Status::Ok();
}

namespace {

// truth/tssm.csv.
Expected<std::vector<TrueTssm>> ReadTrueTssms(const fs::path& truth_dir) {
  Expected<core::CsvTable> ttssm =
      core::CsvTable::Read(truth_dir / "tssm.csv", {"p", "t_s", "l_m", "x_m", "y_m", "z_m"});
  if (!ttssm.ok()) return ttssm.status();
  std::vector<TrueTssm> true_tssms;
  for (size_t r = 0; r < ttssm->rows(); ++r) {
    true_tssms.push_back({static_cast<int>(*ttssm->Integer(r, "p")), *ttssm->Double(r, "l_m"),
                          Eigen::Vector3d(*ttssm->Double(r, "x_m"), *ttssm->Double(r, "y_m"),
                                          *ttssm->Double(r, "z_m")),
                          *ttssm->Double(r, "t_s")});
  }
  return true_tssms;
}

// Only a fused/ made from the dataset this truth describes is scored: what
// both were made from, or why they cannot be scored together.
Expected<json> Provenance(const json& truth, const json& fusion, const fs::path& truth_dir,
                          const fs::path& fused_dir) {
  const std::string made_from =
      fusion.value("provenance", json::object()).value("dataset_hash", std::string());
  const std::string described = truth.value("dataset_hash", std::string());
  if (made_from.empty() || described.empty())
    return Status::Error(
        (made_from.empty() ? fused_dir / "fusion.json" : truth_dir / "truth.json").string() +
        ": no dataset_hash (written by an older trisense?); run it again");
  if (made_from != described)
    return Status::Error(fused_dir.string() + " was made from another dataset (" + made_from +
                         ") than " + truth_dir.string() + " describes (" + described +
                         "); fuse that dataset again");
  Expected<std::string> truth_hash = core::FolderHash(truth_dir);
  if (!truth_hash.ok()) return truth_hash.status();
  return json{{"dataset_hash", described},
              {"truth_hash", *truth_hash},
              {"scenario", truth.value("scenario", std::string())},
              {"seed", truth.value("seed", json())},
              {"version", TRISENSE_VERSION}};
}

// Sync: each frame's fused scan against the scan the GPR origin truly was
// at, in mm of travel.
Expected<json> SyncErrorMm(const json& truth, const json& fusion, const core::CsvTable& tscans,
                           const std::vector<core::StampedPose>& tcam) {
  const auto& tt = truth["T_cam_from_gpr_true"];
  const auto tr = tt["translation_m"].get<std::vector<double>>();
  const auto tq = tt["rotation_xyzw"].get<std::vector<double>>();
  const core::Rigid3d cam_from_gpr(Eigen::Quaterniond(tq[3], tq[0], tq[1], tq[2]),
                                   Eigen::Vector3d(tr[0], tr[1], tr[2]));
  const double spm =
      *tscans.Double(tscans.rows() - 1, "j") / *tscans.Double(tscans.rows() - 1, "l_m");
  // Every scan's true position (not only the posed ones: index j is scan j).
  std::vector<Eigen::Vector3d> true_scans;
  for (size_t r = 0; r < tscans.rows(); ++r) {
    Expected<double> x = tscans.Double(r, "x_m"), y = tscans.Double(r, "y_m");
    if (!x.ok()) return x.status();
    if (!y.ok()) return y.status();
    true_scans.emplace_back(*x, *y, 0.0);
  }
  const std::vector<double> frame_scans = fusion["frame_scans"].get<std::vector<double>>();
  const std::vector<int> frame_index = fusion["frame_index"].get<std::vector<int>>();
  std::vector<double> sync_err;
  size_t cursor = 0;
  for (size_t k = 0; k < frame_index.size(); ++k) {
    const Eigen::Vector3d g = (tcam[frame_index[k]].world_from_sensor * cam_from_gpr).translation;
    // Nearest true scan position, searched a metre forward from the last
    // frame's (the track comes back over itself on later passes, so a
    // global search would find the wrong pass).
    const size_t reach = static_cast<size_t>(spm);
    size_t best = cursor;
    double best_d = 1e18;
    for (size_t j = cursor; j < true_scans.size() && j < cursor + reach; ++j) {
      const double d = (true_scans[j] - g).head<2>().squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
    cursor = best;
    // Sub-scan: project onto the segment towards the neighbour.
    double fraction = 0.0;
    if (best + 1 < true_scans.size()) {
      const Eigen::Vector2d seg = (true_scans[best + 1] - true_scans[best]).head<2>();
      if (seg.squaredNorm() > 0)
        fraction =
            std::clamp((g - true_scans[best]).head<2>().dot(seg) / seg.squaredNorm(), -1.0, 1.0);
    }
    sync_err.push_back(1000.0 * std::abs(frame_scans[k] - (best + fraction)) / spm);
  }
  return SummaryJson(sync_err);
}
// Absolute positions, anchored on the first TSSM only (no fit): what a crew
// gets when it ties the survey to one surveyed plate edge. The TSSMs' and
// posed scans' errors, and the share of scans within their 95 % interval
// (the sigma models the along-track error and the scale only).
json AnchoredErrors(const json& final_tssms, const std::vector<core::StampedPose>& fcam,
                    const std::vector<core::StampedPose>& tcam,
                    const std::vector<TrueTssm>& true_tssms,
                    const std::map<int, Eigen::Vector3d>& paired,
                    const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                    const std::vector<double>& scan_sigma) {
  json out;
  std::optional<double> first_t;
  for (const json& t : final_tssms) {
    if (t.contains("t_s") && (!first_t || t["t_s"].get<double>() < *first_t))
      first_t = t["t_s"].get<double>();
  }
  const std::optional<core::Rigid3d> anchor =
      first_t ? AnchorAt(fcam, tcam, *first_t) : std::nullopt;
  if (anchor) {
    const core::Rigid3d& deck_from_w = *anchor;
    std::vector<double> abs_tssm, abs_scan;
    for (const TrueTssm& t : true_tssms) {
      if (paired.count(t.p))
        abs_tssm.push_back(1000.0 * (deck_from_w * paired.at(t.p) - t.xyz).norm());
    }
    for (size_t i = 0; i < a.size(); ++i) abs_scan.push_back((deck_from_w * a[i] - b[i]).norm());
    out["tssm_abs_error_mm"] = SummaryJson(abs_tssm);
    out["gpr_abs_error_m"] = SummaryJson(abs_scan);
    // The share of posed scans whose anchored error lies within their 95 %
    // interval (the sigma models the along-track error and the scale only).
    if (scan_sigma.size() == abs_scan.size() && !abs_scan.empty()) {
      size_t inside = 0;
      for (size_t i = 0; i < abs_scan.size(); ++i)
        inside += abs_scan[i] <= 1.959964 * scan_sigma[i];
      out["gpr_in_95"] = static_cast<double>(inside) / abs_scan.size();
    } else {
      out["gpr_in_95"] = nullptr;
    }
  } else {
    out["tssm_abs_error_mm"] = nullptr;
    out["gpr_abs_error_m"] = nullptr;
    out["gpr_in_95"] = nullptr;
  }
  return out;
}

// The headline distance's 1 sigma as the fusion says it (fusion.json
// uncertainty: the two ends' localisation, the scale's and the wheel's
// random walk over the distance), and the error in its units.
json HeadlineSigma(const json& fusion, double d_est, double d_gt) {
  if (!fusion.contains("uncertainty")) return {{"d_est_sigma_m", nullptr}};
  const json& u = fusion["uncertainty"];
  const double edge = u["tssm_sigma_m"].get<double>();
  const double scale = u["encoder_scale_sigma"].get<double>();
  const double walk = u.value("encoder_walk_sigma_m_per_sqrt_m", 0.0);
  const double sigma =
      std::sqrt(2.0 * edge * edge + scale * scale * d_est * d_est + walk * walk * d_est);
  return {{"d_est_sigma_m", sigma},
          {"d_est_z", (d_est - d_gt) / sigma},
          {"d_est_in_95", std::abs(d_est - d_gt) <= 1.959964 * sigma ? 1 : 0}};
}

// A missing camera pose at either end of the first pass's span (TSSMs
// p_first, p_last), named as the cause; empty when both ends had one.
std::string NoPoseAtSpan(const std::vector<TrueTssm>& true_tssms, int p_first, int p_last,
                         const std::map<int, Eigen::Vector3d>& paired,
                         const std::vector<int>& frame_index, const std::vector<double>& posed_t) {
  for (const TrueTssm& t : true_tssms) {
    if ((t.p == p_first || t.p == p_last) && !paired.count(t.p)) {
      const std::string why = NoPoseAt(t.p == p_first ? "first plate edge" : "last plate edge",
                                       t.t_s, frame_index, posed_t);
      if (!why.empty()) return why;
    }
  }
  return "";
}

// The frames the VO posed (tracked or relocalised) by vo_frames.csv, if any.
Status ReadVoPosed(const fs::path& fused_dir, std::vector<int>* frame_index,
                   std::vector<double>* posed_t) {
  if (!fs::exists(fused_dir / "vo_frames.csv")) return Status::Ok();
  Expected<core::CsvTable> vo =
      core::CsvTable::Read(fused_dir / "vo_frames.csv", {"index", "t_s", "status"});
  if (!vo.ok()) return vo.status();
  for (size_t r = 0; r < vo->rows(); ++r) {
    const std::string status = *vo->String(r, "status");
    if (status != "tracked" && status != "relocalized") continue;
    frame_index->push_back(static_cast<int>(*vo->Integer(r, "index")));
    posed_t->push_back(*vo->Double(r, "t_s"));
  }
  return Status::Ok();
}

}  // namespace

Expected<json> EvaluateRun(const fs::path& run) { return Evaluate(run / "truth", run / "fused"); }

namespace {

// The wheel's figures, from truth.json (null without a first-pass span).
json WheelFigures(const json& truth) {
  const bool has_span = truth["span"].is_object();
  json m;
  m["d_gt_m"] = has_span ? truth["d_gt_m"] : json(nullptr);
  for (const char* key : {"e_wheel_m", "e_wheel_pct", "e_max_m", "e_max_pct"})
    m[key] = has_span ? truth[key] : json(nullptr);
  return m;
}

// |distance between TSSMs a and b of `tssms` - reference|, or null when the
// fusion has either.
json DistanceError(const std::vector<TrueTssm>& true_tssms, const json& tssms, int a, int b,
                   double reference) {
  const std::map<int, Eigen::Vector3d> paired = Pair(true_tssms, tssms);
  if (!paired.count(a) || !paired.count(b)) return nullptr;
  return std::abs((paired.at(b) - paired.at(a)).norm() - reference);
}

// e_tri (%) after each stage, for the ablation.
json StageAblation(const json& stages, const std::vector<TrueTssm>& true_tssms, int p_first,
                   int p_last, double d_gt, double e_tri) {
  json ablation;
  for (const char* stage : {"global_scale", "scale", "optimized"}) {
    const json e = stages.contains(stage)
                       ? DistanceError(true_tssms, stages[stage]["tssms"], p_first, p_last, d_gt)
                       : json(nullptr);
    ablation[stage] = e.is_null() ? json(nullptr) : json(100.0 * e.get<double>() / d_gt);
  }
  ablation["resynced"] = 100.0 * e_tri / d_gt;
  return ablation;
}

// The positions against the truth: the georeferenced scans (ATE after the
// SE(3) alignment of W onto the deck frame, posed and unposed apart), the
// TSSMs and camera centres in it, the errors anchored on the first TSSM,
// and the sync error.
Expected<json> PositionErrors(const fs::path& truth_dir, const fs::path& fused_dir,
                              const json& truth, const json& fusion,
                              const std::vector<TrueTssm>& true_tssms,
                              const std::map<int, Eigen::Vector3d>& paired,
                              const json& final_tssms) {
  json m;
  std::vector<Eigen::Vector3d> a, b, unposed_a, unposed_b;
  std::vector<double> scan_sigma;
  TS_RETURN_IF_ERROR(MatchScans(fused_dir, truth_dir, &a, &b, &unposed_a, &unposed_b, &scan_sigma));
  if (a.size() < 3)
    return Status::Error((fused_dir / "gpr_scans.csv").string() +
                         ": fewer than three posed scans to align on");
  const core::Sim3d to_deck = core::AlignUmeyama(a, b, false);
  Expected<core::CsvTable> tscans =
      core::CsvTable::Read(truth_dir / "gpr_scans.csv", {"j", "l_m", "x_m", "y_m"});
  if (!tscans.ok()) return tscans.status();
  // Every scan (DESIGN.md section 5), aligned on the posed ones.
  std::vector<double> gpr_err;
  for (size_t i = 0; i < a.size(); ++i) gpr_err.push_back((to_deck * a[i] - b[i]).norm());
  m["ate_gpr_posed_m"] = SummaryJson(gpr_err);
  // Scans without a pose of their own (gpr_scans.csv posed 0), apart.
  std::vector<double> unposed_err;
  for (size_t i = 0; i < unposed_a.size(); ++i)
    unposed_err.push_back((to_deck * unposed_a[i] - unposed_b[i]).norm());
  m["scans_unposed"] = unposed_a.size();
  if (!unposed_err.empty()) m["ate_gpr_unposed_m"] = SummaryJson(unposed_err);
  gpr_err.insert(gpr_err.end(), unposed_err.begin(), unposed_err.end());
  m["ate_gpr_m"] = SummaryJson(gpr_err);
  // TSSM localisation in the same alignment.
  std::vector<double> tssm_err;
  for (const TrueTssm& t : true_tssms) {
    if (paired.count(t.p)) tssm_err.push_back(1000.0 * (to_deck * paired.at(t.p) - t.xyz).norm());
  }
  m["tssm_error_mm"] = SummaryJson(tssm_err);
  // Camera centres.
  Expected<std::vector<core::StampedPose>> fcam =
      core::ReadTum(fused_dir / "camera_trajectory.tum");
  if (!fcam.ok()) return fcam.status();
  Expected<std::vector<core::StampedPose>> tcam = core::ReadTum(truth_dir / "camera_poses.tum");
  if (!tcam.ok()) return tcam.status();
  std::vector<Eigen::Vector3d> ca, cb;
  MatchCentres(*fcam, *tcam, &ca, &cb);
  if (ca.size() >= 3) {
    const core::Sim3d cam_to_deck = core::AlignUmeyama(ca, cb, false);
    std::vector<double> cam_err;
    for (size_t i = 0; i < ca.size(); ++i) cam_err.push_back((cam_to_deck * ca[i] - cb[i]).norm());
    m["ate_camera_m"] = SummaryJson(cam_err);
  }
  m.update(AnchoredErrors(final_tssms, *fcam, *tcam, true_tssms, paired, a, b, scan_sigma));
  Expected<json> sync_error = SyncErrorMm(truth, fusion, *tscans, *tcam);
  if (!sync_error.ok()) return sync_error.status();
  m["sync_error_mm"] = *sync_error;
  Expected<json> map = MapErrors(truth_dir, fused_dir, truth, to_deck);
  if (!map.ok()) return map.status();
  m.update(*map);
  return m;
}

// What the run was: each stage's wall time, the VO's frames and source, kappa.
json RunFacts(const json& fusion) {
  json m, walls;
  for (const auto& [name, stage] : fusion["stages"].items()) {
    if (stage.contains("wall_s")) walls[name] = stage["wall_s"];
  }
  m["stage_wall_s"] = walls;
  m["fusion_wall_s"] = fusion["wall_s"];
  m["frames"] = fusion["vo"]["frames"];
  m["frames_tracked"] = fusion["vo"]["frames_tracked"];
  m["vo_source"] = fusion["vo"].value("source", std::string("trisense"));
  m["vo_lost_spans"] = fusion["vo"].value("lost_spans", json::array());
  m["vo_maps_started"] = fusion["vo"].value("maps_started", json(nullptr));
  m["vo_maps_merged"] = fusion["vo"].value("maps_merged", json(nullptr));
  m["vo_loops_closed"] = fusion["vo"].value("loops_closed", json(nullptr));
  if (fusion["vo"].contains("import")) m["vo_import"] = fusion["vo"]["import"];
  m["encoder_scale"] = fusion["encoder_scale"];
  return m;
}

// The longest span without a camera pose, in seconds of the camera clock
// (from the last posed frame before it to the first after; 0 without one).
Expected<double> LongestLostS(const fs::path& fused_dir) {
  if (!fs::exists(fused_dir / "vo_frames.csv")) return 0.0;
  Expected<core::CsvTable> vo =
      core::CsvTable::Read(fused_dir / "vo_frames.csv", {"index", "t_s", "status"});
  if (!vo.ok()) return vo.status();
  double longest = 0.0, last_posed = NAN;
  bool in_gap = false;
  for (size_t r = 0; r < vo->rows(); ++r) {
    const std::string status = *vo->String(r, "status");
    const double t = *vo->Double(r, "t_s");
    const bool posed = status == "tracked" || status == "relocalized";
    if (posed) {
      if (in_gap && !std::isnan(last_posed)) longest = std::max(longest, t - last_posed);
      last_posed = t;
      in_gap = false;
    } else {
      in_gap = true;
    }
  }
  if (in_gap && !std::isnan(last_posed) && vo->rows() > 0)
    longest = std::max(longest, *vo->Double(vo->rows() - 1, "t_s") - last_posed);
  return longest;
}

}  // namespace

// Why a failed fusion failed: its reason, after a missing camera pose at
// either end of the span when that is the cause (the VO's frames,
// vo_frames.csv, are written before any later stage).
Expected<std::string> FailedFusionReason(const json& fusion, const fs::path& fused_dir,
                                         const std::vector<TrueTssm>& true_tssms, int p_first,
                                         int p_last, bool has_span) {
  const std::string reason = fusion.value("reason", std::string("fusion failed"));
  std::vector<int> frame_index;
  std::vector<double> posed_t;
  if (has_span) TS_RETURN_IF_ERROR(ReadVoPosed(fused_dir, &frame_index, &posed_t));
  const std::string why = NoPoseAtSpan(true_tssms, p_first, p_last, {}, frame_index, posed_t);
  return why.empty() ? reason : why + "; the fusion: " + reason;
}

// Why the span's first or last TSSM has no fused partner: a missing camera
// pose there when that is why.
Expected<std::string> MissingSpanReason(const json& fusion, const fs::path& fused_dir,
                                        const std::vector<TrueTssm>& true_tssms, int p_first,
                                        int p_last, const std::map<int, Eigen::Vector3d>& paired) {
  std::vector<double> posed_t;
  if (fs::exists(fused_dir / "camera_trajectory.tum")) {
    Expected<std::vector<core::StampedPose>> cams =
        core::ReadTum(fused_dir / "camera_trajectory.tum");
    if (!cams.ok()) return cams.status();
    for (const core::StampedPose& c : *cams) posed_t.push_back(c.t_s);
  }
  const std::string why = NoPoseAtSpan(true_tssms, p_first, p_last, paired,
                                       fusion.value("frame_index", std::vector<int>()), posed_t);
  return why.empty()
             ? std::string("the first pass's first or last TSSM was not found by the fusion")
             : why;
}

Expected<json> Evaluate(const fs::path& truth_dir, const fs::path& fused_dir) {
  Expected<json> truth = ReadJsonFile(truth_dir / "truth.json");
  if (!truth.ok()) return truth.status();
  Expected<std::vector<TrueTssm>> read_tssms = ReadTrueTssms(truth_dir);
  if (!read_tssms.ok()) return read_tssms.status();
  const std::vector<TrueTssm>& true_tssms = *read_tssms;
  json m = WheelFigures(*truth);
  const bool has_span = (*truth)["span"].is_object();
  const double d_gt = has_span ? (*truth)["d_gt_m"].get<double>() : NAN;
  Expected<json> fusion = ReadJsonFile(fused_dir / "fusion.json");
  if (!fusion.ok()) return fusion.status();
  Expected<json> provenance = Provenance(*truth, *fusion, truth_dir, fused_dir);
  if (!provenance.ok()) return provenance.status();
  m["provenance"] = *provenance;
  const auto fail = [&](const std::string& reason) {
    m["e_tri_m"] = nullptr;
    m["e_tri_pct"] = nullptr;
    m["status"] = "failed";
    m["reason"] = reason;
    return m;
  };
  if (!has_span && (*fusion)["status"] == "ok")
    return fail("the truth has no first-pass span (fewer than two crossings on pass 1)");
  const int p_first = has_span ? (*truth)["span"]["p_first"].get<int>() : -1,
            p_last = has_span ? (*truth)["span"]["p_last"].get<int>() : -1;
  if ((*fusion)["status"] != "ok") {
    Expected<std::string> why =
        FailedFusionReason(*fusion, fused_dir, true_tssms, p_first, p_last, has_span);
    if (!why.ok()) return why.status();
    return fail(*why);
  }
  const json& stages = (*fusion)["stages"];
  const json final_tssms = stages["optimize"]["rounds"].back()["tssms"];
  const std::map<int, Eigen::Vector3d> paired = Pair(true_tssms, final_tssms);
  if (!paired.count(p_first) || !paired.count(p_last)) {
    Expected<std::string> why =
        MissingSpanReason(*fusion, fused_dir, true_tssms, p_first, p_last, paired);
    if (!why.ok()) return why.status();
    return fail(*why);
  }
  const double d_est = (paired.at(p_last) - paired.at(p_first)).norm();
  const double e_tri = std::abs(d_est - d_gt);
  m["e_tri_m"] = e_tri;
  m["e_tri_pct"] = 100.0 * e_tri / d_gt;
  m["status"] = "ok";
  m["reason"] = "";
  // The headline distance as the fusion says it, with the fusion's own 1 sigma.
  m["d_est_m"] = d_est;
  m.update(HeadlineSigma(*fusion, d_est, d_gt));
  // The whole survey: first to last true TSSM.
  const TrueTssm& first_all = true_tssms.front();
  const TrueTssm& last_all = true_tssms.back();
  m["e_tri_all_m"] = DistanceError(true_tssms, final_tssms, first_all.p, last_all.p,
                                   (last_all.xyz - first_all.xyz).norm());
  m["tssm_true"] = true_tssms.size();
  m["tssm_fused"] = final_tssms.size();
  m["tssm_missed"] = true_tssms.size() - paired.size();
  m["e_tri_pct_by_stage"] = StageAblation(stages, true_tssms, p_first, p_last, d_gt, e_tri);
  Expected<json> positions =
      PositionErrors(truth_dir, fused_dir, *truth, *fusion, true_tssms, paired, final_tssms);
  if (!positions.ok()) return positions.status();
  m.update(*positions);
  m.update(RunFacts(*fusion));
  Expected<double> lost = LongestLostS(fused_dir);
  if (!lost.ok()) return lost.status();
  m["vo_lost_max_s"] = *lost;
  return m;
}

}  // namespace trisense::eval
