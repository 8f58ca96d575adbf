#include "core/io/tum.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/file_util.h"

namespace trisense::core {
namespace {

TEST(Tum, RoundTripKeepsPosesBitExact) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    poses.push_back({0.2 * i + 1e-7, Rigid3d(q, Eigen::Vector3d(i * 0.1, -i, 1.0 / (i + 1)))});
  }
  const auto path = std::filesystem::temp_directory_path() / "trisense_tum_test.tum";
  ASSERT_TRUE(WriteTum(path, poses).ok());
  Expected<std::vector<StampedPose>> back = ReadTum(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ((*back)[i].t_s, poses[i].t_s);
    EXPECT_EQ((*back)[i].world_from_sensor.translation, poses[i].world_from_sensor.translation);
    EXPECT_EQ((*back)[i].world_from_sensor.rotation.coeffs(),
              poses[i].world_from_sensor.rotation.coeffs());
  }
}

TEST(Tum, ShortLineIsAnErrorWithLineNumber) {
  const auto path = std::filesystem::temp_directory_path() / "trisense_tum_bad.tum";
  ASSERT_TRUE(WriteTextFile(path, "# header\n0 1 2 3 0 0 0 1\n1 2 3\n").ok());
  Expected<std::vector<StampedPose>> back = ReadTum(path);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find(":3:"), std::string::npos) << back.status().message();
}

}  // namespace
}  // namespace trisense::core
