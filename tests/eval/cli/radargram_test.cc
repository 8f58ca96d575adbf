// `trisense radargram` on a field file nobody here wrote, and its errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>

#include "core/io/image.h"
#include "tests/test_util.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;

const fs::path kRealFile = fs::path(TRISENSE_SHARED_DIR) / "data" / "gssi" / "FILE____032.DZT";

int RunCli(const std::string& args) {
  const std::string cmd = std::string(TRISENSE_CLI) + " " + args + " 2>/dev/null";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

TEST(RadargramCli, DrawsTheSir3000File) {
  if (!fs::exists(kRealFile)) GTEST_SKIP() << "no ../shared/data/gssi here";
  const fs::path png = testing::TempDir("radargram") / "real.png";
  ASSERT_EQ(RunCli("radargram " + kRealFile.string() + " --out " + png.string()), 0);
  core::Expected<core::ImageRgb8> img = core::ReadPng(png);
  ASSERT_TRUE(img.ok());
  // 1040 scans across, the plot 600 px high plus axes.
  EXPECT_EQ(img->width, 1040 + 140);
  EXPECT_EQ(img->height, 600 + 84);
  // The plot is not flat grey: the reflectors show.
  double mean = 0.0, var = 0.0;
  int n = 0;
  for (int y = 100; y < 600; ++y) {
    for (int x = 100; x < 1100; ++x, ++n) mean += img->Pixel(x, y)[0];
  }
  mean /= n;
  for (int y = 100; y < 600; ++y) {
    for (int x = 100; x < 1100; ++x) var += std::pow(img->Pixel(x, y)[0] - mean, 2) / n;
  }
  EXPECT_GT(std::sqrt(var), 20.0);
}

TEST(RadargramCli, BadInputIsExitCode2) {
  const fs::path dir = testing::TempDir("radargram_bad");
  EXPECT_EQ(RunCli("radargram /nonexistent.dzt --out " + (dir / "x.png").string()), 2);
  if (fs::exists(kRealFile)) {
    EXPECT_EQ(RunCli("radargram " + kRealFile.string() + " --channel 3 --out " +
                     (dir / "x.png").string()),
              2);
    EXPECT_EQ(RunCli("radargram " + kRealFile.string() + " --time-zero 9999 --out " +
                     (dir / "x.png").string()),
              2);
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace trisense::eval
