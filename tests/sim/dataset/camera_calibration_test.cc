// The camera as a crew's calibration and recorder give it: each Brown-Conrady
// term's error drawn with its sd (and the others' draws kept), the readout
// of a rolling shutter in calib.yaml, and JPEG frames as the camera writes
// them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/io/camera_dataset.h"
#include "core/io/file_util.h"
#include "core/io/image.h"
#include "sim/dataset/simulate.h"
#include "tests/test_util.h"

namespace trisense::sim {
namespace {

Scenario Base(const std::vector<Override>& overrides = {}) {
  core::Expected<Scenario> s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml", overrides);
  return Idealised(s.value());
}

TEST(CameraCalibration, EachDistortionTermErrsByItsOwnSd) {
  Scenario s = Base();
  s.camera.calib_error_k1 = 0.004;
  s.camera.calib_error_k2 = 0.01;
  s.camera.calib_error_p1 = 0.0005;
  s.camera.calib_error_p2 = 0.0002;
  const core::CameraModel truth = ScenarioCamera(s);
  double sq[4] = {0, 0, 0, 0};
  const int seeds = 600;
  for (int seed = 1; seed <= seeds; ++seed) {
    s.seed = static_cast<std::uint64_t>(seed);
    const core::CameraModel c = CalibratedCamera(s);
    sq[0] += std::pow(c.k1 - truth.k1, 2);
    sq[1] += std::pow(c.k2 - truth.k2, 2);
    sq[2] += std::pow(c.p1 - truth.p1, 2);
    sq[3] += std::pow(c.p2 - truth.p2, 2);
  }
  const double sd[4] = {0.004, 0.01, 0.0005, 0.0002};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(std::sqrt(sq[i] / seeds), sd[i], 0.1 * sd[i]) << "term " << i;
}

TEST(CameraCalibration, NewTermsLeaveTheOthersDrawsAsTheyWere) {
  Scenario s = Base();
  s.camera.calib_error_px = 0.3;
  s.camera.calib_error_k1 = 0.005;
  const core::CameraModel before = CalibratedCamera(s);
  s.camera.calib_error_k2 = 0.01;
  s.camera.calib_error_p1 = 0.001;
  const core::CameraModel after = CalibratedCamera(s);
  EXPECT_EQ(before.fx, after.fx);
  EXPECT_EQ(before.cy, after.cy);
  EXPECT_EQ(before.k1, after.k1);
  EXPECT_NE(before.k2, after.k2);
  EXPECT_NE(before.p1, after.p1);
  EXPECT_EQ(before.p2, after.p2);  // its sd is still 0
}

TEST(CameraCalibration, CalibYamlCarriesTheRollingShuttersReadout) {
  Scenario s = Base();
  s.camera.rolling_shutter_s = 0.025;
  const core::CameraModel c = CalibratedCamera(s);
  const std::filesystem::path file = testing::TempDir("calib_rs") / "calib.yaml";
  ASSERT_TRUE(core::WriteTextFile(file, core::FormatCalib(c)).ok());
  const core::Expected<core::CameraModel> read = core::ReadCalib(file);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_DOUBLE_EQ(read->rolling_shutter_s, 0.025);
  // A global shutter writes no such line, and an old calib.yaml reads as one.
  s.camera.rolling_shutter_s = 0.0;
  EXPECT_EQ(core::FormatCalib(CalibratedCamera(s)).find("rolling_shutter_s"), std::string::npos);
}

// JPEG frames: files a decoder reads, close to the lossless frame, and the
// pixels a study holds in memory are the decoded file's.
TEST(CameraCalibration, JpegFramesAreWhatTheCameraWrites) {
  const Scenario s = Base({{"camera.width_px", "320"}, {"camera.height_px", "240"}});
  Scenario jpeg = s;
  jpeg.camera.jpeg_quality = 85;
  const World world(s);
  const CartMotion motion(s);
  const CameraRenderer renderer(world, ScenarioCamera(s), s.camera.supersampling);
  const core::ImageRgb8 raw = RenderSurveyFrame(s, renderer, motion, 3, 1.2, 1);
  const std::vector<std::uint8_t> png = EncodeFrame(s, raw);
  const std::vector<std::uint8_t> file = EncodeFrame(jpeg, raw);
  ASSERT_GE(file.size(), 3u);
  EXPECT_EQ(file[0], 0xFF);  // a JPEG's start-of-image marker
  EXPECT_EQ(file[1], 0xD8);
  EXPECT_LT(file.size(), png.size() / 2);
  const core::ImageRgb8 decoded = core::DecodeImage(file).value();
  const core::ImageRgb8 held = AsRecorded(jpeg, raw);
  EXPECT_EQ(held.data, decoded.data);
  EXPECT_EQ(AsRecorded(s, raw).data, raw.data);  // PNG is lossless
  double err = 0.0;
  for (size_t i = 0; i < raw.data.size(); ++i) err += std::pow(raw.data[i] - decoded.data[i], 2);
  const double psnr = 10.0 * std::log10(255.0 * 255.0 / (err / raw.data.size()));
  EXPECT_GT(psnr, 30.0);
  EXPECT_LT(psnr, 60.0);  // and it did compress
}

}  // namespace
}  // namespace trisense::sim
