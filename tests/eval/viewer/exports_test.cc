// The 3D exports of a fused run (fused/landmarks.ply, gpr_curtain.ply,
// trajectory.ply) read back with the PLY reader and checked against the
// geometry they claim, and `trisense view` on a run, on a run without its
// images, and on folders that are not runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/geometry/principal_axes.h"
#include "core/io/csv.h"
#include "core/io/image.h"
#include "core/io/ply.h"
#include "core/io/tum.h"
#include "tests/cli_runner.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::testing {
namespace {

namespace fs = std::filesystem;

class ExportsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new fs::path(TempDir("exports") / "run");
    // The idealised world: an exact calibration, so the map is as flat as the deck.
    const CliResult r = RunCli("run " + sim::IdealisedScenarioFile("straight_line") + " --out " +
                               run_->string() + " --seed 57");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete run_; }
  static fs::path Fused(const std::string& name) { return *run_ / "fused" / name; }

  // The fused GPR origins, frame W.
  static std::vector<Eigen::Vector3d> GprOrigins() {
    const core::CsvTable t =
        core::CsvTable::Read(Fused("gpr_scans.csv"), {"x_m", "y_m", "z_m"}).value();
    std::vector<Eigen::Vector3d> out;
    for (size_t r = 0; r < t.rows(); ++r)
      out.emplace_back(t.Double(r, "x_m").value(), t.Double(r, "y_m").value(),
                       t.Double(r, "z_m").value());
    return out;
  }

  // How flat the map is about that plane: a robust 1 sigma of the points'
  // distances (1.4826 x their median) and the share of gross outliers
  // (beyond 5 cm). Not the rms: over a few thousand points it is set by the
  // handful that a low-parallax triangulation puts far off (on this survey
  // the worst five, up to 0.5 m off, make an rms of 0.018 m that is 0.011 m
  // without them; with the former extractor, detecting twice the features it
  // kept, the rms was 0.010, 0.014 and 0.011 m on seeds 57, 58 and 59).
  struct Flatness {
    double robust_sigma_m = 0.0;
    double share_beyond_5cm = 0.0;
  };
  // Least-squares plane of the map points (grey vertices of landmarks.ply):
  // unit normal, centroid and the points' flatness about it.
  static void DeckPlane(Eigen::Vector3d* normal, Eigen::Vector3d* centroid, Flatness* flatness) {
    const core::PlyMesh map = core::ReadPly(Fused("landmarks.ply")).value();
    std::vector<Eigen::Vector3d> deck;
    for (size_t i = 0; i < map.vertices.size(); ++i) {
      if (map.colours[i][0] == map.colours[i][1]) deck.push_back(map.vertices[i]);  // grey
    }
    ASSERT_GT(deck.size(), 100u);
    const core::PrincipalAxes plane = core::FitPrincipalAxes(deck);
    *centroid = plane.mean;
    *normal = plane.PlaneNormal();
    std::vector<double> distance;
    for (const Eigen::Vector3d& p : deck) distance.push_back(std::abs(normal->dot(p - *centroid)));
    std::nth_element(distance.begin(), distance.begin() + distance.size() / 2, distance.end());
    flatness->robust_sigma_m = 1.4826 * distance[distance.size() / 2];
    flatness->share_beyond_5cm =
        static_cast<double>(
            std::count_if(distance.begin(), distance.end(), [](double d) { return d > 0.05; })) /
        static_cast<double>(distance.size());
  }

  static fs::path* run_;
};

fs::path* ExportsTest::run_ = nullptr;

TEST_F(ExportsTest, MapPointsLieOnTheDeckPlaneInMetres) {
  Eigen::Vector3d normal, centroid;
  Flatness flatness;
  DeckPlane(&normal, &centroid, &flatness);
  std::printf("map points: robust sigma %.4f m from their plane, %.2f %% beyond 5 cm\n",
              flatness.robust_sigma_m, 100 * flatness.share_beyond_5cm);
  EXPECT_LE(flatness.robust_sigma_m, 0.01);
  EXPECT_LE(flatness.share_beyond_5cm, 0.02);
  // Metric: the GPR origins (on the deck) lie on the same plane, and the
  // first camera (the origin of W) about the rig's height (1.2 m) above it.
  for (const Eigen::Vector3d& g : GprOrigins()) EXPECT_LT(std::abs(normal.dot(g - centroid)), 0.03);
  EXPECT_NEAR(std::abs(normal.dot(-centroid)), 1.2, 0.05);
}

TEST_F(ExportsTest, CurtainHangsFromTheGprTrackAlongTheDeckNormal) {
  const core::PlyMesh curtain = core::ReadPly(Fused("gpr_curtain.ply")).value();
  const std::vector<Eigen::Vector3d> gpr = GprOrigins();
  Eigen::Vector3d normal, centroid;
  Flatness flatness;
  DeckPlane(&normal, &centroid, &flatness);
  ASSERT_GT(curtain.vertices.size(), 1000u);
  ASSERT_EQ(curtain.colours.size(), curtain.vertices.size());
  ASSERT_GT(curtain.faces.size(), curtain.vertices.size());
  // Every vertex lies straight below (or at) a GPR origin: along the deck's
  // normal to within 1 degree (the fusion's plane and this test's fit differ
  // a little), at a depth within the radargram's range.
  const double tilt = std::tan(1.0 * M_PI / 180.0);
  int on_track = 0;
  double deepest = 0;
  for (const Eigen::Vector3d& v : curtain.vertices) {
    double best = 1e9, depth = 0;
    for (const Eigen::Vector3d& g : gpr) {
      const Eigen::Vector3d d = v - g;
      const double h = std::abs(normal.dot(d));
      const double across = (d - normal.dot(d) * normal).norm() - h * tilt;
      if (across < best) {
        best = across;
        depth = h;
      }
    }
    ASSERT_LT(best, 1e-3);
    on_track += depth < 1e-3;
    deepest = std::max(deepest, depth);
  }
  // The top edge is the track itself, from its first scan to its last.
  const size_t columns = static_cast<size_t>(on_track);
  EXPECT_GE(columns, std::min<size_t>(gpr.size(), 1000) - 1);
  double first = 1e9, last = 1e9;
  for (const Eigen::Vector3d& v : curtain.vertices) {
    first = std::min(first, (v - gpr.front()).norm());
    last = std::min(last, (v - gpr.back()).norm());
  }
  EXPECT_LT(first, 1e-3);
  EXPECT_LT(last, 1e-3);
  // straight_line: 8 ns at eps_r 6.25 (v = 0.12 m/ns), less the direct wave's delay.
  EXPECT_GT(deepest, 0.3);
  EXPECT_LT(deepest, 0.48);
  // Grey levels of a real radargram, not one flat colour.
  int dark = 0, light = 0;
  for (const auto& c : curtain.colours) {
    dark += c[0] < 64;
    light += c[0] > 192;
  }
  EXPECT_GT(dark, 100);
  EXPECT_GT(light, 100);
}

TEST_F(ExportsTest, TrajectoryHoldsTheCameraAndGprTracksAsPolylines) {
  const core::PlyMesh t = core::ReadPly(Fused("trajectory.ply")).value();
  const std::vector<core::StampedPose> cams = core::ReadTum(Fused("camera_trajectory.tum")).value();
  const std::vector<Eigen::Vector3d> gpr = GprOrigins();
  ASSERT_EQ(t.vertices.size(), cams.size() + gpr.size());
  EXPECT_EQ(t.edges.size(), cams.size() - 1 + gpr.size() - 1);
  for (size_t i = 0; i < cams.size(); ++i)
    EXPECT_LT((t.vertices[i] - cams[i].world_from_sensor.translation).norm(), 1e-5);
  for (size_t j = 0; j < gpr.size(); ++j)
    EXPECT_LT((t.vertices[cams.size() + j] - gpr[j]).norm(), 1e-5);
  for (const auto& e : t.edges) EXPECT_EQ(e[1], e[0] + 1);
}

TEST_F(ExportsTest, ViewWritesThePageAndAWorldSnapshot) {
  const CliResult r = RunCli("view " + run_->string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"index.html", "viewer.js", "data.js", "three.min.js", "OrbitControls.js",
                        "radargram.png", "world.png", "overlays/0000.js"})
    EXPECT_TRUE(fs::exists(*run_ / "viewer" / f)) << f;
  const std::string html = core::ReadTextFile(*run_ / "viewer" / "index.html").value();
  EXPECT_EQ(html.find("http"), std::string::npos) << "the page must work offline";
  // The snapshot shows the survey: many colours, and ink away from the background.
  const core::ImageRgb8 png = core::ReadPng(*run_ / "viewer" / "world.png").value();
  std::set<int> colours;
  size_t inked = 0;
  for (size_t i = 0; i < png.data.size(); i += 3) {
    colours.insert(png.data[i] << 16 | png.data[i + 1] << 8 | png.data[i + 2]);
    inked += png.data[i] + png.data[i + 1] + png.data[i + 2] < 600;
  }
  EXPECT_GT(colours.size(), 50u);
  EXPECT_GT(inked, png.data.size() / 3 / 100);
}

TEST_F(ExportsTest, ViewShowsARunWithoutItsImagesAndRefusesWhatIsNotARun) {
  const fs::path copy = TempDir("exports_copy") / "run";
  fs::copy(*run_, copy, fs::copy_options::recursive);
  fs::remove_all(copy / "dataset" / "camera" / "images");
  fs::remove_all(copy / "viewer");
  CliResult r = RunCli("view " + copy.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("images not kept"), std::string::npos) << r.err;
  EXPECT_NE(core::ReadTextFile(copy / "viewer" / "data.js").value().find("\"images\":false"),
            std::string::npos);

  fs::remove_all(copy / "fused");
  r = RunCli("view " + copy.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no fused/fusion.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(copy / "viewer.partial"));
  r = RunCli("view " + (copy / "nowhere").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a run folder"), std::string::npos) << r.err;
}

TEST(ViewerOfAFailedRun, NamesTheReasonAndTheStageThatFailed) {
  const fs::path run = TempDir("exports_failed") / "run";
  CliResult r =
      RunCli("run " + std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml --out " +
             run.string() + " --set camera.width_px=320 --set camera.height_px=240" +
             " --set landmarks.0.y_m=1.2 --set landmarks.1.y_m=-1.2");
  ASSERT_EQ(r.code, 1) << r.err;
  const nlohmann::ordered_json fusion = ReadJsonFile(run / "fused" / "fusion.json");
  ASSERT_EQ(fusion["status"], "failed");
  const std::string stage = fusion["failed_stage"].get<std::string>();
  EXPECT_TRUE(fusion["stages"].contains(stage)) << stage;
  r = RunCli("view " + run.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string data = core::ReadTextFile(run / "viewer" / "data.js").value();
  EXPECT_NE(data.find("\"failed_stage\":\"" + stage + "\""), std::string::npos);
  EXPECT_NE(data.find("\"reason\":" + fusion["reason"].dump()), std::string::npos);
}

}  // namespace
}  // namespace trisense::testing
