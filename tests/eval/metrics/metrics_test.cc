// eval/metrics on hand-made truth/ and fused/ folders, where every figure is
// known: the span of Table I, TSSMs paired one to one by encoder reading, a
// missed TSSM, a failed fusion, a fused/ from another dataset.
#include "eval/metrics/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/io/file_util.h"
#include "tests/test_util.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// A straight survey along x: the GPR origin at (s, 0, 0) at path length s,
// the encoder reading l = 1.01 s; true crossings at s = 1.0, 1.3, 2.0, 2.3.
struct Survey {
  fs::path truth, fused;
  std::vector<double> crossing_s;
  json fusion;
  json tssms = json::array();  // the fused ones

  explicit Survey(const std::string& name, std::vector<double> crossings = {1.0, 1.3, 2.0, 2.3})
      : crossing_s(std::move(crossings)) {
    const fs::path root = testing::TempDir("metrics_" + name);
    truth = root / "truth";
    fused = root / "fused";
    fs::create_directories(truth);
    fs::create_directories(fused);
    std::string tssm = "p,edge,t_s,x_m,y_m,z_m,s_m,l_m\n";
    for (size_t p = 0; p < crossing_s.size(); ++p) {
      const double s = crossing_s[p];
      tssm += std::to_string(p) + ",0," + std::to_string(s) + "," + std::to_string(s) + ",0,0," +
              std::to_string(s) + "," + std::to_string(1.01 * s) + "\n";
    }
    Write(truth / "tssm.csv", tssm);
    const double d_gt = 1.3;  // from p = 0 to p = 3
    const json t = {
        {"span", {{"p_first", 0}, {"p_last", 3}}},
        {"d_gt_m", d_gt},
        {"e_wheel_m", 0.013},
        {"e_wheel_pct", 1.0},
        {"e_max_m", 0.02 * 1.313},
        {"e_max_pct", 2.02},
        {"dataset_hash", "h64:0000000000000001"},
        {"seed", 7},
        {"scenario", "hand_made"},
        {"T_cam_from_gpr_true",
         {{"translation_m", {0.0, 0.0, 1.0}}, {"rotation_xyzw", {0.0, 0.0, 0.0, 1.0}}}}};
    Write(truth / "truth.json", t.dump());
    // Scans every 1 cm of path; frames every 10 cm.
    std::string scans = "j,l_m,s_m,x_m,y_m,z_m\n", fscans = "j,l_m,x_m,y_m,z_m,qx,qy,qz,qw\n";
    std::string cam = "", fcam = "";
    for (int j = 0; j <= 300; ++j) {
      const double s = 0.01 * j;
      scans += std::to_string(j) + "," + std::to_string(1.01 * s) + "," + std::to_string(s) + "," +
               std::to_string(s) + ",0,0\n";
      fscans += std::to_string(j) + "," + std::to_string(1.01 * s) + "," + std::to_string(s) +
                ",0,0,0,0,0,1\n";
    }
    json frame_scans = json::array(), frame_index = json::array();
    for (int k = 0; k <= 30; ++k) {
      const double s = 0.1 * k;
      cam += std::to_string(0.2 * k) + " " + std::to_string(s) + " 0 -1 0 0 0 1\n";
      fcam += std::to_string(0.2 * k) + " " + std::to_string(s) + " 0 -1 0 0 0 1\n";
      frame_scans.push_back(10.0 * k);
      frame_index.push_back(k);
    }
    Write(truth / "gpr_scans.csv", scans);
    Write(truth / "camera_poses.tum", cam);
    Write(fused / "gpr_scans.csv", fscans);
    Write(fused / "camera_trajectory.tum", fcam);
    for (size_t p = 0; p < crossing_s.size(); ++p) AddFused(1.01 * crossing_s[p], crossing_s[p]);
    fusion = {{"status", "ok"},
              {"provenance", {{"dataset_hash", "h64:0000000000000001"}}},
              {"frame_scans", frame_scans},
              {"frame_index", frame_index},
              {"vo", {{"frames", 31}, {"frames_tracked", 31}}},
              {"encoder_scale", 1.0},
              {"wall_s", 1.0}};
  }
  void AddFused(double l_m, double x_m) {
    // The camera moves at 0.5 m/s: at x it is t = 2 x.
    tssms.push_back({{"l_m", l_m}, {"t_s", 2.0 * x_m}, {"gpr_m", {x_m, 0.0, 0.0}}});
  }
  json Evaluate() {
    fusion["stages"] = {{"optimize", {{"rounds", json::array({{{"tssms", tssms}}})}}}};
    Write(fused / "fusion.json", fusion.dump());
    const core::Expected<json> m = eval::Evaluate(truth, fused);
    EXPECT_TRUE(m.ok()) << m.status().message();
    return m.ok() ? *m : json();
  }
  static void Write(const fs::path& p, const std::string& text) {
    ASSERT_TRUE(core::WriteTextFile(p, text).ok());
  }
};

TEST(Metrics, ScansWithoutAPoseOfTheirOwnAreScoredApart) {
  Survey survey("unposed");
  // The last 11 scans took the last frame's pose (posed 0): 5 cm off along the track.
  std::string fscans = "j,l_m,x_m,y_m,z_m,qx,qy,qz,qw,posed\n";
  for (int j = 0; j <= 300; ++j) {
    const bool posed = j < 290;
    const double s = 0.01 * j + (posed ? 0.0 : 0.05);
    fscans += std::to_string(j) + "," + std::to_string(0.0101 * j) + "," + std::to_string(s) +
              ",0,0,0,0,0,1," + (posed ? "1" : "0") + "\n";
  }
  Survey::Write(survey.fused / "gpr_scans.csv", fscans);
  const json m = survey.Evaluate();
  EXPECT_EQ(m["scans_unposed"], 11);
  // Aligned on the posed scans: those fit exactly, the others are 5 cm off.
  EXPECT_LT(m["ate_gpr_posed_m"]["max"].get<double>(), 1e-6);
  EXPECT_NEAR(m["ate_gpr_unposed_m"]["median"].get<double>(), 0.05, 1e-6);
  // ate_gpr_m is over every scan.
  EXPECT_NEAR(m["ate_gpr_m"]["max"].get<double>(), 0.05, 1e-6);
  EXPECT_NEAR(m["ate_gpr_m"]["median"].get<double>(), 0.0, 1e-6);
}

// Scans before the first posed frame (posed 0) leave the sync's figure
// alone: each frame's scan is found among every true scan, not the posed
// ones (it was off by the 50 unposed scans, 0.5 m, before).
TEST(Metrics, SyncErrorIsNotShiftedByUnposedScansAtTheStart) {
  Survey survey("unposed_start");
  std::string fscans = "j,l_m,x_m,y_m,z_m,qx,qy,qz,qw,posed\n";
  for (int j = 0; j <= 300; ++j) {
    const bool posed = j >= 50;
    fscans += std::to_string(j) + "," + std::to_string(0.0101 * j) + "," +
              std::to_string(posed ? 0.01 * j : 0.5) + ",0,0,0,0,0,1," + (posed ? "1" : "0") + "\n";
  }
  Survey::Write(survey.fused / "gpr_scans.csv", fscans);
  const json m = survey.Evaluate();
  EXPECT_EQ(m["scans_unposed"], 50);
  EXPECT_NEAR(m["sync_error_mm"]["max"].get<double>(), 0.0, 1e-6);
}

// The GPR origins 2 cm to the side of where the camera puts them, as an
// error of the calibrated T_cam_from_gpr would: a rigid offset that the
// SE(3)-aligned ATE removes and the first-TSSM anchor keeps.
TEST(Metrics, AbsolutePositionsAnchoredOnTheFirstTssmKeepARigidOffset) {
  Survey s("anchor");
  std::string fscans = "j,l_m,x_m,y_m,z_m,qx,qy,qz,qw\n";
  for (int j = 0; j <= 300; ++j)
    fscans += std::to_string(j) + "," + std::to_string(0.0101 * j) + "," +
              std::to_string(0.01 * j) + ",0.02,0,0,0,0,1\n";
  Survey::Write(s.fused / "gpr_scans.csv", fscans);
  for (json& t : s.tssms) t["gpr_m"][1] = 0.02;
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "ok");
  EXPECT_NEAR(m["ate_gpr_m"]["max"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(m["tssm_error_mm"]["max"].get<double>(), 0.0, 1e-3);
  EXPECT_NEAR(m["gpr_abs_error_m"]["median"].get<double>(), 0.02, 1e-6);
  EXPECT_NEAR(m["gpr_abs_error_m"]["max"].get<double>(), 0.02, 1e-6);
  EXPECT_NEAR(m["tssm_abs_error_mm"]["median"].get<double>(), 20.0, 1e-3);
  EXPECT_TRUE(m["gpr_in_95"].is_null());  // gpr_scans.csv without sigma_m
}

// gpr_in_95: the share of posed scans whose anchored error (here 2 cm, a
// rigid offset) lies within 1.96 of their sigma_m: the first 101 of 301 with
// 1.5 cm, the others with 0.5 cm.
TEST(Metrics, ScansWithinTheir95PercentInterval) {
  Survey s("scan_sigma");
  std::string fscans = "j,l_m,x_m,y_m,z_m,qx,qy,qz,qw,posed,sigma_m\n";
  for (int j = 0; j <= 300; ++j)
    fscans += std::to_string(j) + "," + std::to_string(0.0101 * j) + "," +
              std::to_string(0.01 * j) + ",0.02,0,0,0,0,1,1," + (j <= 100 ? "0.015" : "0.005") +
              "\n";
  Survey::Write(s.fused / "gpr_scans.csv", fscans);
  for (json& t : s.tssms) t["gpr_m"][1] = 0.02;
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "ok");
  EXPECT_NEAR(m["gpr_in_95"].get<double>(), 101.0 / 301.0, 1e-12);
}

TEST(Metrics, TheSpanOfTableIFromThePairedTssms) {
  Survey s("span");
  s.tssms[3]["gpr_m"][0] = 2.3 + 0.004;  // the last virtual GPR pose 4 mm long
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "ok");
  EXPECT_NEAR(m["e_tri_m"].get<double>(), 0.004, 1e-12);
  EXPECT_NEAR(m["e_tri_pct"].get<double>(), 100 * 0.004 / 1.3, 1e-10);
  EXPECT_DOUBLE_EQ(m["e_wheel_pct"].get<double>(), 1.0);
  EXPECT_EQ(m["tssm_missed"], 0);
  EXPECT_NEAR(m["tssm_error_mm"]["max"].get<double>(), 4.0, 0.5);
  EXPECT_NEAR(m["ate_gpr_m"]["rmse"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(m["gpr_abs_error_m"]["max"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(m["sync_error_mm"]["max"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(m["provenance"]["seed"], 7);
  EXPECT_EQ(m["provenance"]["dataset_hash"], "h64:0000000000000001");
  EXPECT_TRUE(m["d_est_sigma_m"].is_null());  // a fusion.json without its uncertainty
}

// d_est_m with the fusion's 1 sigma: the two span ends' localisation and the
// encoder scale's share of the distance.
TEST(Metrics, TheHeadlineDistanceWithItsSigma) {
  Survey s("sigma");
  s.tssms[3]["gpr_m"][0] = 2.3 + 0.004;
  s.fusion["uncertainty"] = {{"tssm_sigma_m", 0.002}, {"encoder_scale_sigma", 0.001}};
  const json m = s.Evaluate();
  EXPECT_NEAR(m["d_est_m"].get<double>(), 1.304, 1e-12);
  const double sigma = std::hypot(std::sqrt(2.0) * 0.002, 0.001 * 1.304);
  EXPECT_NEAR(m["d_est_sigma_m"].get<double>(), sigma, 1e-12);
  EXPECT_NEAR(m["d_est_z"].get<double>(), 0.004 / sigma, 1e-9);
  EXPECT_EQ(m["d_est_in_95"], 1);  // 4 mm off, 1.28 sigma
  Survey far("sigma_far");
  far.tssms[3]["gpr_m"][0] = 2.3 + 0.008;  // 2.6 sigma
  far.fusion["uncertainty"] = s.fusion["uncertainty"];
  EXPECT_EQ(far.Evaluate()["d_est_in_95"], 0);
  // The wheel's slips walk over the distance: sigma^2 grows by walk^2 d.
  far.fusion["uncertainty"]["encoder_walk_sigma_m_per_sqrt_m"] = 0.005;
  const json walked = far.Evaluate();
  EXPECT_NEAR(walked["d_est_sigma_m"].get<double>(),
              std::sqrt(2.0 * 0.002 * 0.002 + std::pow(0.001 * 1.308, 2) + 0.005 * 0.005 * 1.308),
              1e-12);
  EXPECT_EQ(walked["d_est_in_95"], 1);  // 8 mm off, 1.3 sigma of 6.2 mm
}

TEST(Metrics, PairsByEncoderReadingNotByOrder) {
  Survey s("order");
  std::swap(s.tssms[0], s.tssms[2]);
  s.AddFused(5.0, 4.9);  // spurious, far from every true crossing
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "ok");
  EXPECT_NEAR(m["e_tri_m"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(m["tssm_fused"], 5);
  EXPECT_EQ(m["tssm_missed"], 0);
}

TEST(Metrics, AMissedInnerTssmIsCountedAndTheSpanStands) {
  Survey s("missed");
  s.tssms.erase(1);
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "ok");
  EXPECT_EQ(m["tssm_missed"], 1);
}

TEST(Metrics, AMissedOuterTssmFailsTheTrial) {
  Survey s("outer");
  s.tssms.erase(0);
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "failed");
  EXPECT_NE(m["reason"].get<std::string>().find("first or last TSSM"), std::string::npos);
  EXPECT_TRUE(m["e_tri_m"].is_null());
  EXPECT_DOUBLE_EQ(m["e_wheel_pct"].get<double>(), 1.0);  // the wheel's figure stays
}

TEST(Metrics, OneFusedTssmNeverStandsForTwo) {
  // Two true crossings 4 cm apart (l = 1.01 and 1.0504) and one fused TSSM
  // within tolerance of both: it pairs with the closer one only.
  Survey s("one_to_one", {1.0, 1.04, 2.0, 2.3});
  s.tssms = json::array();
  s.AddFused(1.03, 1.02);
  s.AddFused(2.02, 2.0);
  s.AddFused(2.323, 2.3);
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "ok");
  EXPECT_EQ(m["tssm_missed"], 1);
  // The first true crossing (1.01, 2 cm away) got it: the span is scored.
  EXPECT_NEAR(m["e_tri_m"].get<double>(), std::abs((2.3 - 1.02) - 1.3), 1e-12);
}

TEST(Metrics, AFailedFusionIsAFailedTrialWithItsReason) {
  Survey s("failed");
  s.fusion["status"] = "failed";
  s.fusion["reason"] = "no plate edges found in the images";
  const json m = s.Evaluate();
  EXPECT_EQ(m["status"], "failed");
  EXPECT_EQ(m["reason"], "no plate edges found in the images");
  EXPECT_TRUE(m["e_tri_pct"].is_null());
}

TEST(Metrics, RefusesAFusedFolderFromAnotherDataset) {
  Survey s("stale");
  s.fusion["provenance"]["dataset_hash"] = "h64:0000000000000002";
  s.fusion["stages"] = {{"optimize", {{"rounds", json::array({{{"tssms", s.tssms}}})}}}};
  Survey::Write(s.fused / "fusion.json", s.fusion.dump());
  const core::Expected<json> m = Evaluate(s.truth, s.fused);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("was made from another dataset"), std::string::npos);
}

}  // namespace
}  // namespace trisense::eval
