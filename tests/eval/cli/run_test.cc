// `trisense run` end to end on straight_line, checked through its files as a
// user or a script would: the metrics of DESIGN.md section 5, the fused
// outputs, per-stage wall times, `evaluate` reproducing metrics.json; and a
// survey whose plates the cart never crosses, which fails as a result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/file_util.h"
#include "core/io/rig.h"

#include <Eigen/Core>
#include "tests/cli_runner.h"
#include "tests/sim/dataset/simulated.h"
#include "tests/test_util.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using Result = testing::CliResult;
using testing::RunCli;

json ReadJson(const fs::path& path) { return json::parse(core::ReadTextFile(path).value()); }

const std::string kStraight = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";

const fs::path& StraightRun() {
  static const fs::path out = [] {
    const fs::path dir = testing::TempDir("run_straight") / "run";
    const Result r = RunCli("run " + kStraight + " --out " + dir.string() + " --seed 3");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("TABLE I"), std::string::npos) << r.out;
    return dir;
  }();
  return out;
}

TEST(Run, MetricsOfDesignSection5) {
  const json m = ReadJson(StraightRun() / "metrics.json");
  ASSERT_EQ(m["status"], "ok") << m["reason"];
  for (const char* key : {"e_tri_m", "e_wheel_m", "e_max_m", "d_gt_m", "e_tri_pct", "e_wheel_pct",
                          "e_max_pct", "e_tri_all_m"}) {
    ASSERT_TRUE(m[key].is_number()) << key;
    EXPECT_TRUE(std::isfinite(m[key].get<double>())) << key;
  }
  const double d = m["d_gt_m"];
  EXPECT_NEAR(d, 2.0, 0.01);  // the two plates' outer edges, 2 m apart
  for (const char* e : {"e_tri", "e_wheel", "e_max"}) {
    EXPECT_NEAR(m[std::string(e) + "_pct"].get<double>(),
                100.0 * m[std::string(e) + "_m"].get<double>() / d, 1e-9)
        << e;
  }
  // Eq. (12) recomputed from the true crossings: the encoder's distance
  // between the outer edges against the tape-measure distance.
  const core::CsvTable tssm =
      core::CsvTable::Read(StraightRun() / "truth/tssm.csv", {"l_m", "x_m", "y_m", "z_m"}).value();
  const auto at = [&](size_t r) {
    return Eigen::Vector3d(*tssm.Double(r, "x_m"), *tssm.Double(r, "y_m"), *tssm.Double(r, "z_m"));
  };
  const size_t last = tssm.rows() - 1;
  const double d_gt = (at(last) - at(0)).norm();
  EXPECT_NEAR(m["d_gt_m"].get<double>(), d_gt, 1e-9);
  EXPECT_NEAR(m["e_wheel_m"].get<double>(),
              std::abs(*tssm.Double(last, "l_m") - *tssm.Double(0, "l_m") - d_gt), 1e-9);
  EXPECT_LT(m["e_tri_pct"].get<double>(), m["e_wheel_pct"].get<double>());
  EXPECT_EQ(m["tssm_true"], 4);
  EXPECT_EQ(m["tssm_missed"], 0);
  EXPECT_EQ(m["frames_tracked"], m["frames"]);
}

TEST(Run, FusedOutputs) {
  const fs::path fused = StraightRun() / "fused";
  for (const char* f : {"camera_trajectory.tum", "vo_trajectory.tum", "gpr_scans.csv", "tssm.csv",
                        "landmarks.ply", "fusion.json"}) {
    EXPECT_TRUE(fs::exists(fused / f)) << f;
  }
  // A metric pose for every GPR scan of the DZT.
  const core::DztFile dzt = core::ReadDzt(StraightRun() / "dataset/gpr/line.dzt").value();
  const core::CsvTable scans =
      core::CsvTable::Read(fused / "gpr_scans.csv", {"j", "l_m", "x_m", "y_m", "z_m", "qw"})
          .value();
  EXPECT_EQ(scans.rows(), static_cast<size_t>(dzt.scans()));
  EXPECT_EQ(core::CsvTable::Read(fused / "tssm.csv", {"p", "scan", "l_m"}).value().rows(), 4u);
  EXPECT_EQ(core::ReadTextFile(fused / "landmarks.ply").value().rfind("ply\n", 0), 0u);
  // Per-stage wall times; the optimisation no slower than the VO.
  const json f = ReadJson(fused / "fusion.json");
  EXPECT_EQ(f["status"], "ok");
  // The stages' wall times are parts of the whole: each positive, together
  // no more than the fusion's.
  double stages_s = 0.0;
  for (const char* stage : {"vo", "gpr_events", "image_edges", "virtual_poses", "correspondence",
                            "scale", "sync", "optimize", "georef"}) {
    ASSERT_TRUE(f["stages"][stage]["wall_s"].is_number()) << stage;
    EXPECT_GT(f["stages"][stage]["wall_s"].get<double>(), 0.0) << stage;
    stages_s += f["stages"][stage]["wall_s"].get<double>();
  }
  EXPECT_LE(stages_s, f["wall_s"].get<double>());
  EXPECT_GT(stages_s, 0.5 * f["wall_s"].get<double>());
  EXPECT_LE(f["stages"]["optimize"]["wall_s"].get<double>(),
            f["stages"]["vo"]["wall_s"].get<double>());
  // Eq. (10) converged: every solve in Ceres' CONVERGENCE, none stalled, G
  // within its tolerance, the sync settled, and the last solve to the tight
  // tolerance (fusion.optimize.function_tolerance's default).
  const json& optimize = f["stages"]["optimize"];
  EXPECT_EQ(optimize["stalled_solves"], 0);
  EXPECT_TRUE(optimize["g_converged"].get<bool>());
  EXPECT_TRUE(optimize["resync_converged"].get<bool>());
  double last_tolerance = 0.0;
  for (const json& round : optimize["rounds"]) {
    for (const json& solve : round["solves"]) {
      EXPECT_EQ(solve["termination"], "CONVERGENCE") << solve.dump();
      last_tolerance = solve["function_tolerance"].get<double>();
    }
  }
  EXPECT_EQ(last_tolerance, 1e-3);
}

// `run` makes the deck plans; the run's report shows them: both layers, a
// mark for every pick, an outline for every fused plate, a line per lane.
TEST(Run, TheReportShowsTheDeckPlans) {
  const fs::path map = StraightRun() / "map";
  for (const char* f : {"surface.tif", "surface.png", "gpr_slice.tif", "gpr_slice.png",
                        "rebar_picks.csv", "plates.csv", "map.json"})
    EXPECT_TRUE(fs::exists(map / f)) << f;
  const Result r = RunCli("report " + StraightRun().string());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path report = StraightRun() / "report";
  EXPECT_TRUE(fs::exists(report / "plan_surface.png"));
  EXPECT_TRUE(fs::exists(report / "plan_gpr_slice.png"));
  const std::string html = core::ReadTextFile(report / "index.html").value();
  const auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
    return n;
  };
  const size_t picks = core::CsvTable::Read(map / "rebar_picks.csv", {"x_m", "y_m"}).value().rows();
  EXPECT_GT(picks, 0u);
  EXPECT_EQ(count("<circle "), picks);
  const core::CsvTable plates = core::CsvTable::Read(map / "plates.csv", {"visit"}).value();
  size_t whole = 0;
  for (size_t i = 0; i < plates.rows(); ++i) whole += plates.Integer(i, "visit").value() < 0;
  EXPECT_EQ(count("<polygon "), whole);
  EXPECT_EQ(count("<polyline "), ReadJson(map / "map.json")["lanes"].size());
  EXPECT_NE(html.find("spurious picks"), std::string::npos) << "the plans' scores";
}

// Debian's gdalinfo reads the plans' GeoTIFFs as map.json says they are:
// size, origin (the extent's top-left corner) and pixel spacing.
TEST(Run, GdalinfoReadsThePlansGeoreference) {
  const fs::path map = StraightRun() / "map";
  const json m = ReadJson(map / "map.json");
  for (const auto& [plan, spacing] :
       {std::pair{"surface", "px_m"}, std::pair{"gpr_slice", "cell_m"}}) {
    const fs::path out = testing::TempDir("gdalinfo") / (std::string(plan) + ".json");
    const std::string cmd = "gdalinfo -json " + (map / m[plan]["tif"].get<std::string>()).string() +
                            " >" + out.string() + " 2>/dev/null";  // PROJ: "no geodetic CRS"
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const json info = ReadJson(out);
    EXPECT_EQ(info["size"][0], m[plan]["width"]) << plan;
    EXPECT_EQ(info["size"][1], m[plan]["height"]) << plan;
    const json& t = info["geoTransform"];
    const double px = m[plan][spacing].get<double>();
    EXPECT_DOUBLE_EQ(t[0].get<double>(), m["extent_m"]["min_x"].get<double>()) << plan;
    EXPECT_DOUBLE_EQ(t[3].get<double>(), m["extent_m"]["max_y"].get<double>()) << plan;
    EXPECT_DOUBLE_EQ(t[1].get<double>(), px) << plan;
    EXPECT_DOUBLE_EQ(t[5].get<double>(), -px) << plan;
    // A local engineering system (WKT2's ENGCRS), named for the plan frame.
    const std::string wkt = info["coordinateSystem"]["wkt"].get<std::string>();
    EXPECT_EQ(wkt.rfind("ENGCRS[\"trisense deck plan frame P\"", 0), 0u) << plan << ": " << wkt;
  }
}

TEST(Run, TheGlobalScaleVariantIsTheAblationsAlone) {
  // The production fusion does not compute the ablation's global-scale
  // variant; `--global-scale-variant` records it beside the same fusion.
  const fs::path& plain = StraightRun();
  EXPECT_FALSE(ReadJson(plain / "fused/fusion.json")["stages"].contains("global_scale"));
  EXPECT_TRUE(ReadJson(plain / "metrics.json")["e_tri_pct_by_stage"]["global_scale"].is_null());
  const fs::path dir = testing::TempDir("run_global_scale") / "run";
  const Result r = RunCli("run " + kStraight + " --seed 3 --global-scale-variant --simulated " +
                          plain.string() + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json fusion = ReadJson(dir / "fused/fusion.json");
  ASSERT_TRUE(fusion["stages"].contains("global_scale"));
  EXPECT_EQ(fusion["stages"]["global_scale"]["tssms"].size(),
            fusion["stages"]["scale"]["tssms"].size());
  const json metrics = ReadJson(dir / "metrics.json");
  EXPECT_GT(metrics["e_tri_pct_by_stage"]["global_scale"].get<double>(), 0.0);
  for (const char* file : {"tssm.csv", "gpr_scans.csv", "camera_trajectory.tum"})
    EXPECT_EQ(core::ReadTextFile(dir / "fused" / file).value(),
              core::ReadTextFile(plain / "fused" / file).value())
        << file;
}

TEST(Run, EvaluateReproducesTheMetrics) {
  const fs::path dir = StraightRun();
  const json before = ReadJson(dir / "metrics.json");
  const Result r = RunCli("evaluate " + dir.string());
  EXPECT_EQ(r.code, 0) << r.err;
  json after = ReadJson(dir / "metrics.json");
  EXPECT_EQ(after, before);
}

// The files of a fused/ folder that must not depend on anything but the dataset.
const char* const kFusedFiles[] = {"vo_trajectory.tum", "vo_frames.csv", "camera_trajectory.tum",
                                   "gpr_scans.csv",     "tssm.csv",      "landmarks.ply"};

json WithoutTimes(json m) {
  m.erase("stage_wall_s");
  m.erase("fusion_wall_s");
  return m;
}

TEST(Run, ProvenanceTiesResultsToTheirDataset) {
  const json m = ReadJson(StraightRun() / "metrics.json");
  const json f = ReadJson(StraightRun() / "fused/fusion.json");
  const std::string hash = m["provenance"]["dataset_hash"];
  EXPECT_EQ(hash.rfind("h64:", 0), 0u);
  EXPECT_EQ(f["provenance"]["dataset_hash"], hash);
  EXPECT_EQ(ReadJson(StraightRun() / "truth/truth.json")["dataset_hash"], hash);
  EXPECT_EQ(m["provenance"]["seed"], 3);
  EXPECT_EQ(m["provenance"]["scenario"], "straight_line");
  EXPECT_FALSE(m["provenance"]["truth_hash"].get<std::string>().empty());

  // Another seed simulated beside the old fused/: evaluate refuses to score it.
  const fs::path other = testing::TempDir("run_other") / "run";
  Result r = RunCli("simulate " + kStraight + " --seed 4 --out " + other.string() +
                    " --set camera.width_px=320 --set camera.height_px=240");
  ASSERT_EQ(r.code, 0) << r.err;
  fs::copy(StraightRun() / "fused", other / "fused", fs::copy_options::recursive);
  r = RunCli("evaluate " + other.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("was made from another dataset"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(other / "metrics.json"));

  // A folder that holds a run is not simulated into without --force, and
  // --force removes every old output first.
  r = RunCli("simulate " + kStraight + " --seed 5 --out " + other.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("already holds a run (dataset, truth, fused"), std::string::npos) << r.err;
  r = RunCli("simulate " + kStraight + " --seed 5 --force --out " + other.string() +
             " --set camera.width_px=320 --set camera.height_px=240");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(other / "fused"));
  EXPECT_EQ(ReadJson(other / "truth/truth.json")["seed"], 5);
}

TEST(Run, FusesTheSameWithNoTruthInReach) {
  const fs::path away = testing::TempDir("run_away");
  fs::copy(StraightRun() / "dataset", away / "dataset", fs::copy_options::recursive);
  const Result r = RunCli("fuse " + (away / "dataset").string() + " --out " + away.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* file : kFusedFiles) {
    EXPECT_EQ(core::ReadTextFile(away / "fused" / file).value(),
              core::ReadTextFile(StraightRun() / "fused" / file).value())
        << file;
  }
}

// fused/fusion_config.yaml is the configuration the run used, every key
// resolved: `fuse --config` with it reproduces the run's fused files byte for
// byte (fusion.json up to its wall times, testing::WithoutWallTimes), fusion keys set in the
// scenario included; and a --config value changes the run.
TEST(Run, TheResolvedFusionConfigReproducesTheRun) {
  const fs::path root = testing::TempDir("run_config");
  Result r = RunCli("run " + kStraight + " --seed 3 --out " + (root / "run").string() +
                    " --set fusion.optimize.beta_max=1e7 --set fusion.vo.extractor.features=1200");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path config = root / "run/fused/fusion_config.yaml";
  const std::string text = core::ReadTextFile(config).value();
  EXPECT_NE(text.find("  beta_max: 1e+07\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    features: 1200\n"), std::string::npos) << text;
  r = RunCli("fuse " + (root / "run/dataset").string() + " --config " + config.string() +
             " --out " + (root / "again").string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const fs::directory_entry& e : fs::directory_iterator(root / "run/fused")) {
    const std::string name = e.path().filename().string();
    const fs::path again = root / "again/fused" / name;
    ASSERT_TRUE(fs::exists(again)) << name;
    if (name == "fusion.json") {
      EXPECT_EQ(testing::WithoutWallTimes(ReadJson(again)),
                testing::WithoutWallTimes(ReadJson(e.path())));
    } else {
      EXPECT_EQ(core::ReadTextFile(again).value(), core::ReadTextFile(e.path()).value()) << name;
    }
  }
  // The same dataset with the defaults: another VO, other files.
  r = RunCli("fuse " + (root / "run/dataset").string() + " --out " + (root / "defaults").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(core::ReadTextFile(root / "defaults/fused/vo_trajectory.tum").value(),
            core::ReadTextFile(root / "run/fused/vo_trajectory.tum").value());
  // A key the fusion does not have, or a value out of its range: one line, exit 2.
  for (const char* bad : {"fusion.optimize.beta_mx=1", "fusion.optimize.growth=0.5"}) {
    r = RunCli("run " + kStraight + " --out " + (root / "bad").string() + " --set " + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find('='))), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(root / "bad"));
  }
}

TEST(Run, TheSameSeedGivesTheSameFilesForAnyThreadCount) {
  const fs::path root = testing::TempDir("run_threads");
  for (const char* threads : {"1", "2"}) {
    const Result r = RunCli("run " + kStraight + " --seed 3 --threads " + threads + " --out " +
                            (root / threads).string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(WithoutTimes(ReadJson(root / "1/metrics.json")),
            WithoutTimes(ReadJson(root / "2/metrics.json")));
  EXPECT_EQ(WithoutTimes(ReadJson(root / "1/metrics.json")),
            WithoutTimes(ReadJson(StraightRun() / "metrics.json")));
  for (const char* file : kFusedFiles) {
    EXPECT_EQ(core::ReadTextFile(root / "1/fused" / file).value(),
              core::ReadTextFile(root / "2/fused" / file).value())
        << file;
  }
}

// `run --discard-images` (a study's trials) writes no image: the fusion takes
// them from the simulator in memory and fuses exactly what it would have read
// back from the PNGs; only the dataset's hash, which counts the images as
// held, differs. With --simulated (a survey on disk) the flag is refused.
TEST(Run, DiscardedImagesAreFusedFromMemoryAsFromTheirFiles) {
  const fs::path root = testing::TempDir("run_discard");
  Result r =
      RunCli("run " + kStraight + " --seed 3 --discard-images --out " + (root / "run").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(root / "run/dataset/camera/images"));
  EXPECT_TRUE(fs::exists(root / "run/dataset/camera/frames.csv"));
  for (const fs::directory_entry& e : fs::directory_iterator(StraightRun() / "fused")) {
    const std::string name = e.path().filename().string();
    if (name == "fusion.json") continue;
    EXPECT_EQ(core::ReadTextFile(root / "run/fused" / name).value(),
              core::ReadTextFile(e.path()).value())
        << name;
  }
  json held = testing::WithoutWallTimes(ReadJson(root / "run/fused/fusion.json"));
  json read = testing::WithoutWallTimes(ReadJson(StraightRun() / "fused/fusion.json"));
  const json held_hash = held["provenance"]["dataset_hash"];
  EXPECT_NE(held_hash, read["provenance"]["dataset_hash"]);
  held["provenance"].erase("dataset_hash");
  read["provenance"].erase("dataset_hash");
  EXPECT_EQ(held, read);
  json m = WithoutTimes(ReadJson(root / "run/metrics.json"));
  json m_read = WithoutTimes(ReadJson(StraightRun() / "metrics.json"));
  EXPECT_EQ(m["provenance"]["dataset_hash"], held_hash);
  for (json* j : {&m, &m_read}) (*j).erase("provenance");
  EXPECT_EQ(m, m_read);
  r = RunCli("run " + kStraight + " --seed 3 --discard-images --simulated " +
             StraightRun().parent_path().string() + "/run --out " + (root / "linked").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(root / "linked"));
}

// With the plate size the fusion estimates the encoder's scale kappa; every
// output must use it. A 3 % scale error left in the sync would put the
// georeferenced scans up to 3 % of the travel off the truth (2.8 cm rms here;
// 1.2 cm with it).
TEST(Run, TheEstimatedEncoderScaleReachesTheGeoreferencedScans) {
  const fs::path dir = testing::TempDir("run_kappa") / "run";
  const Result r = RunCli("run " + kStraight + " --seed 77 --out " + dir.string() +
                          " --set fusion.use_plate_size=true --set encoder.scale_error=0.03");
  ASSERT_EQ(r.code, 0) << r.err;
  const json fusion = ReadJson(dir / "fused/fusion.json");
  EXPECT_NEAR(fusion["encoder_scale"].get<double>(), 1.03, 0.01);
  const json m = ReadJson(dir / "metrics.json");
  EXPECT_LT(m["ate_gpr_m"]["rmse"].get<double>(), 0.015);
  EXPECT_LT(m["e_tri_pct"].get<double>(), 1.0);
}

// A calibration error of T_cam_from_gpr (sd 2 cm, 2 degrees per axis) is a
// rigid offset of the GPR origin: a distance and an SE(3)-aligned ATE are
// blind to it, the absolute positions anchored on the first TSSM are not
// (in the idealised world, whose own absolute errors are a few millimetres).
TEST(Run, ACalibrationErrorShowsInTheAbsolutePositions) {
  const fs::path root = testing::TempDir("run_calib");
  const std::string ideal = sim::IdealisedScenarioFile("straight_line");
  for (const char* sd : {"0", "0.02"}) {
    const Result r = RunCli("run " + ideal + " --seed 21 --out " + (root / sd).string() +
                            " --set rig.calib_error_m=" + sd +
                            " --set rig.calib_error_deg=" + (std::string(sd) == "0" ? "0" : "2"));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  // The offset this seed drew: the rig.yaml the core got against the truth.
  const auto t = ReadJson(root / "0.02/truth/truth.json")["T_cam_from_gpr_true"]["translation_m"]
                     .get<std::vector<double>>();
  const double offset_mm =
      1000.0 * (core::ReadRig(root / "0.02/dataset/rig.yaml")->cam_from_gpr.translation -
                Eigen::Vector3d(t[0], t[1], t[2]))
                   .norm();
  ASSERT_GT(offset_mm, 15.0) << "seed 21 must draw an offset the test can see";
  const json exact = ReadJson(root / "0/metrics.json");
  const json off = ReadJson(root / "0.02/metrics.json");
  const auto median = [](const json& m, const char* key) { return m[key]["median"].get<double>(); };
  EXPECT_LT(median(exact, "tssm_abs_error_mm"), 15.0);
  EXPECT_LT(median(exact, "gpr_abs_error_m"), 0.015);
  EXPECT_GT(median(off, "tssm_abs_error_mm"), median(exact, "tssm_abs_error_mm") + 0.5 * offset_mm);
  EXPECT_GT(median(off, "gpr_abs_error_m"), median(exact, "gpr_abs_error_m") + 0.5e-3 * offset_mm);
  EXPECT_NEAR(median(off, "tssm_error_mm"), median(exact, "tssm_error_mm"), 2.0);
  EXPECT_NEAR(off["e_tri_pct"].get<double>(), exact["e_tri_pct"].get<double>(), 0.1);
  // rig.yaml says the calibration's 1 sigma as the crew knows it; each scan's
  // sigma carries it, so the offset stays within the scans' 95 % intervals.
  EXPECT_GE(off["gpr_in_95"].get<double>(), 0.9);
  EXPECT_GT(ReadJson(root / "0.02/fused/fusion.json")["uncertainty"]["rig_sigma_m"].get<double>(),
            0.03);
}

TEST(Run, PlatesNeverCrossedFailWithAReason) {
  const fs::path dir = testing::TempDir("run_no_plates") / "run";
  const Result r = RunCli("run " + kStraight + " --out " + dir.string() +
                          " --set landmarks.0.y_m=1.2 --set landmarks.1.y_m=-1.2 --set "
                          "camera.width_px=320 --set camera.height_px=240");
  EXPECT_EQ(r.code, 1) << r.err;
  const json m = ReadJson(dir / "metrics.json");
  EXPECT_EQ(m["status"], "failed");
  EXPECT_FALSE(m["reason"].get<std::string>().empty());
  EXPECT_EQ(ReadJson(dir / "fused/fusion.json")["status"], "failed");
}

// A 1280 x 720 camera with the same field of view: the VO's search radii and
// the plate detector's pixel tolerances scale with the width
// (CameraModel::PixelScale), so it works without retuning, within the
// 640 x 480 figures (field-like straight_line, 30 trials: e_tri at most
// 1.18 %, GPR ATE at most 0.0123 m, TSSM error median at most 10 mm).
TEST(Run, AWiderCameraWorksWithoutRetuning) {
  const fs::path dir = testing::TempDir("run_1280") / "run";
  const Result r = RunCli("run " + kStraight + " --seed 12 --out " + dir.string() +
                          " --set camera.width_px=1280 --set camera.height_px=720");
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = ReadJson(dir / "metrics.json");
  EXPECT_EQ(m["status"], "ok") << m["reason"];
  EXPECT_LT(m["e_tri_pct"].get<double>(), 1.18);
  EXPECT_LT(m["ate_gpr_m"]["rmse"].get<double>(), 0.0123);
  EXPECT_LT(m["tssm_error_mm"]["median"].get<double>(), 10.0);
}

}  // namespace
}  // namespace trisense::eval
