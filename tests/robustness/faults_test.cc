// Algorithmic faults are results, not crashes: surveys the fusion cannot
// (or may not) make sense of end with exit 0 or 1, a metrics.json whose
// status agrees with fusion.json, and a reason when they fail.
#include <gtest/gtest.h>

#include "tests/cli_runner.h"

namespace trisense {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

const std::string kStraight = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";

// Runs straight_line at its shipped 640x480 with `sets`; returns metrics.json after
// checking the outcome is reported, not crashed.
json RunFault(const std::string& name, const std::string& sets) {
  const fs::path dir = testing::TempDir("fault_" + name) / "run";
  const testing::CliResult r =
      testing::RunCli("run " + kStraight + " --out " + dir.string() + " " + sets);
  EXPECT_TRUE(r.code == 0 || r.code == 1) << name << ": exit " << r.code << "\n" << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << name;
  if (!fs::exists(dir / "metrics.json")) {
    ADD_FAILURE() << name << ": no metrics.json\n" << r.err;
    return json::object();
  }
  const json m = testing::ReadJsonFile(dir / "metrics.json");
  const json f = testing::ReadJsonFile(dir / "fused/fusion.json");
  EXPECT_EQ(r.code == 0, m["status"] == "ok") << name;
  if (m["status"] != "ok") {
    EXPECT_EQ(m["status"], "failed") << name;
    EXPECT_FALSE(m["reason"].get<std::string>().empty()) << name;
    EXPECT_TRUE(m["e_tri_pct"].is_null()) << name;
  }
  // A fusion that failed is never scored as ok.
  if (f["status"] != "ok") {
    EXPECT_EQ(m["status"], "failed") << name;
  }
  // The printed table agrees: a dash for a figure the trial has not, and the
  // reason exactly where it failed; never a nan.
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << name << "\n" << r.out;
  EXPECT_EQ(r.out.find("status: failed (") != std::string::npos, m["status"] != "ok")
      << name << "\n"
      << r.out;
  return m;
}

TEST(Faults, NoPlateInView) {
  const json m = RunFault("no_plate", "--set landmarks.0.y_m=1.2 --set landmarks.1.y_m=-1.2");
  EXPECT_EQ(m["status"], "failed");
}

TEST(Faults, APlateTheGprMisses) {
  // The camera sees the second plate beside the track; the GPR passes it by.
  const json m = RunFault("gpr_misses", "--set landmarks.1.y_m=0.45");
  EXPECT_EQ(m["status"], "failed");
  EXPECT_NE(m["reason"].get<std::string>().find("fewer than two"), std::string::npos)
      << m["reason"];
}

TEST(Faults, FewerThanTwoTssms) {
  const json m = RunFault("one_plate", "--set landmarks.1.y_m=-1.2");
  EXPECT_EQ(m["status"], "failed");
}

TEST(Faults, VoLostForAStretch) {
  // Half the frames dropped: long gaps the tracker has to bridge or report.
  RunFault("vo_gaps", "--set camera.dropped_frame_rate=0.5");
}

TEST(Faults, TheCartStandingStill) {
  // 2 cm/s over 0.5 m: almost no parallax between frames, no plate reached.
  const json m = RunFault("still",
                          "--set trajectory.speed_mps=0.02 --set trajectory.end_x_m=0.8 "
                          "--set camera.width_px=160 --set camera.height_px=120");
  EXPECT_EQ(m["status"], "failed");
}

TEST(Faults, APassAlongThePlateEdges) {
  // The track runs along the long edges of both plates instead of across them.
  RunFault("along_edges", "--set landmarks.0.y_m=0.15 --set landmarks.1.y_m=-0.15");
}

TEST(Faults, ACornerClipBeforeTheFirstPlate) {
  // A first plate turned by 45 degrees whose corner the track clips for
  // 5.6 cm: too short a bar for the GPR, so neither side makes TSSMs of it;
  // the truth keeps its two crossings (missed) and the span starts at the
  // next plate's first edge, 1.7 m from the last.
  const json m = RunFault("corner_clip",
                          "--set trajectory.lateral_wander_m=0 --set 'landmarks=["
                          "{x_m: 0.8, y_m: -0.29, yaw_deg: 45, length_m: 0.6, width_m: 0.3},"
                          "{x_m: 1.9, y_m: 0.0, yaw_deg: 0, length_m: 0.6, width_m: 0.3},"
                          "{x_m: 3.0, y_m: 0.0, yaw_deg: 0, length_m: 0.6, width_m: 0.3}]'");
  EXPECT_EQ(m["status"], "ok") << m["reason"];
  EXPECT_NEAR(m["d_gt_m"].get<double>(), 1.7, 0.01);
  EXPECT_EQ(m["tssm_true"], 6);
  EXPECT_EQ(m["tssm_missed"], 2);
}

}  // namespace
}  // namespace trisense
