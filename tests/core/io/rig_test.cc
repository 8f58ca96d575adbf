#include "core/io/rig.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/file_util.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

// A rig.yaml with only what is required: identity extrinsic, a catalogue.
const std::string kMinimalRig =
    "T_cam_from_gpr:\n  translation_m: [0, 0, 1]\n  rotation_xyzw: [0, 0, 0, 1]\n"
    "landmarks:\n  top_colors_rgb: [[0, 0, 0], [255, 0, 0]]\n  checker_cell_m: "
    "0.05\n  dot_diameter_m: 0.01\n";

TEST(Rig, RoundTripsExtrinsicsAndCatalogue) {
  Rig rig;
  rig.cam_from_gpr =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.3, -1, 2).normalized())),
              Eigen::Vector3d(0.01, -0.03, 1.2));
  rig.landmarks.plate_types = {{0.3, 0.6}, {0.5, 0.5}};
  rig.landmarks.checker_cell_m = 0.04;
  rig.cam_from_gpr_sigma_m = 0.004;
  rig.cam_from_gpr_sigma_rad = 0.25 * M_PI / 180.0;
  rig.encoder_scale_sigma = 0.003;
  rig.encoder_walk_sigma_m_per_sqrt_m = 0.0031;
  rig.encoder_turn_walk_sigma_m_per_sqrt_m = 0.0076;
  rig.gpr_antenna = GprAntenna{0.05, 0.04, 0.9};
  const fs::path path = fs::temp_directory_path() / "trisense_rig.yaml";
  ASSERT_TRUE(WriteTextFile(path, FormatRig(rig)).ok());
  Expected<Rig> back = ReadRig(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->cam_from_gpr.translation, rig.cam_from_gpr.translation);
  EXPECT_NEAR(back->cam_from_gpr.rotation.angularDistance(rig.cam_from_gpr.rotation), 0.0, 1e-15);
  ASSERT_EQ(back->landmarks.plate_types.size(), 2u);
  EXPECT_EQ(back->landmarks.plate_types[1].length_m, 0.5);
  EXPECT_EQ(back->landmarks.checker_cell_m, 0.04);
  EXPECT_EQ(back->landmarks.top_colors_rgb[1][0], rig.landmarks.top_colors_rgb[1][0]);
  EXPECT_EQ(back->cam_from_gpr_sigma_m, 0.004);
  EXPECT_NEAR(back->cam_from_gpr_sigma_rad, rig.cam_from_gpr_sigma_rad, 1e-15);
  EXPECT_EQ(back->encoder_scale_sigma, 0.003);
  EXPECT_EQ(back->encoder_walk_sigma_m_per_sqrt_m, 0.0031);
  EXPECT_EQ(back->encoder_turn_walk_sigma_m_per_sqrt_m, 0.0076);
  ASSERT_TRUE(back->gpr_antenna.has_value());
  EXPECT_EQ(back->gpr_antenna->height_m, 0.05);
  EXPECT_EQ(back->gpr_antenna->tx_rx_offset_m, 0.04);
  EXPECT_EQ(back->gpr_antenna->center_freq_ghz, 0.9);
}

// The wheel's calibration is optional (a field rig.yaml may not say it).
TEST(Rig, EncoderSigmasAreOptionalAndChecked) {
  const std::string base = kMinimalRig;
  const fs::path path = fs::temp_directory_path() / "trisense_rig_encoder.yaml";
  ASSERT_TRUE(WriteTextFile(path, base).ok());
  EXPECT_EQ(ReadRig(path).value().encoder_scale_sigma, 0.0);
  EXPECT_EQ(ReadRig(path).value().cam_from_gpr_sigma_m, 0.0);
  EXPECT_EQ(ReadRig(path).value().cam_from_gpr_sigma_rad, 0.0);
  EXPECT_EQ(ReadRig(path).value().encoder_walk_sigma_m_per_sqrt_m, 0.0);
  EXPECT_EQ(ReadRig(path).value().encoder_turn_walk_sigma_m_per_sqrt_m, 0.0);
  const std::string extrinsic =
      "T_cam_from_gpr:\n  translation_m: [0, 0, 1]\n  rotation_xyzw: [0, 0, 0, 1]\n";
  std::string sigma = base;
  sigma.replace(0, extrinsic.size(), extrinsic + "  sigma_rotation_deg: 30\n");
  ASSERT_TRUE(WriteTextFile(path, sigma).ok());
  EXPECT_NE(ReadRig(path).status().message().find(
                "T_cam_from_gpr.sigma_rotation_deg: must be in [0, 20]"),
            std::string::npos)
      << ReadRig(path).status().message();
  ASSERT_TRUE(WriteTextFile(path, base + "encoder:\n  scale_sigma: -1\n").ok());
  EXPECT_NE(ReadRig(path).status().message().find("encoder.scale_sigma: must be in [0, 0.5]"),
            std::string::npos);
  ASSERT_TRUE(WriteTextFile(path, base + "encoder:\n  walk_sigma_m_per_sqrt_m: 0.7\n").ok());
  EXPECT_NE(
      ReadRig(path).status().message().find("encoder.walk_sigma_m_per_sqrt_m: must be in [0, 0.5]"),
      std::string::npos);
  ASSERT_TRUE(WriteTextFile(path, base + "encoder:\n  turn_walk_sigma_m_per_sqrt_m: -0.1\n").ok());
  EXPECT_NE(ReadRig(path).status().message().find(
                "encoder.turn_walk_sigma_m_per_sqrt_m: must be in [0, 0.5]"),
            std::string::npos);
  ASSERT_TRUE(WriteTextFile(path, base + "encoder:\n  scale_sigmas: 0.1\n").ok());
  EXPECT_NE(ReadRig(path).status().message().find("unknown key"), std::string::npos);
}

// The antenna's geometry is optional too; given, it is checked.
TEST(Rig, GprAntennaIsOptionalAndChecked) {
  const std::string base = kMinimalRig;
  const fs::path path = fs::temp_directory_path() / "trisense_rig_gpr.yaml";
  ASSERT_TRUE(WriteTextFile(path, base).ok());
  EXPECT_FALSE(ReadRig(path).value().gpr_antenna.has_value());
  ASSERT_TRUE(
      WriteTextFile(path, base + "gpr:\n  antenna_height_m: 0.02\n  tx_rx_offset_m: 0.03\n").ok());
  const Rig rig = ReadRig(path).value();
  ASSERT_TRUE(rig.gpr_antenna.has_value());
  EXPECT_EQ(rig.gpr_antenna->center_freq_ghz, 0.0);  // the DZT header's
  ASSERT_TRUE(WriteTextFile(path, base + "gpr:\n  antenna_height_m: 0.02\n").ok());
  EXPECT_NE(ReadRig(path).status().message().find("tx_rx_offset_m"), std::string::npos);
  ASSERT_TRUE(
      WriteTextFile(path, base + "gpr:\n  antenna_height_m: 2\n  tx_rx_offset_m: 0.03\n").ok());
  EXPECT_NE(ReadRig(path).status().message().find("gpr.antenna_height_m: must be in [0, 1]"),
            std::string::npos)
      << ReadRig(path).status().message();
}

TEST(Rig, NonUnitQuaternionIsRejected) {
  const fs::path path = fs::temp_directory_path() / "trisense_rig_bad.yaml";
  ASSERT_TRUE(
      WriteTextFile(path,
                    "T_cam_from_gpr:\n  translation_m: [0, 0, 1]\n  rotation_xyzw: [0, 0, 0, 2]\n"
                    "landmarks:\n  top_colors_rgb: [[0, 0, 0], [255, 0, 0]]\n  checker_cell_m: "
                    "0.05\n  dot_diameter_m: 0.01\n")
          .ok());
  Expected<Rig> back = ReadRig(path);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("rotation_xyzw"), std::string::npos)
      << back.status().message();
}

}  // namespace
}  // namespace trisense::core
