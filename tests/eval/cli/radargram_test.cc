// `trisense radargram` on a field file nobody here wrote, and its errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>

#include "core/io/file_util.h"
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
  ASSERT_TRUE(fs::exists(kRealFile)) << "../shared/data/gssi is part of every checkout";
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
  const std::string out = " --out " + (dir / "x.png").string();
  EXPECT_EQ(RunCli("radargram /nonexistent.dzt" + out), 2);
  ASSERT_TRUE(fs::exists(kRealFile));
  for (const char* option :
       {"--channel 3", "--time-zero 9999", "--time-zero soon", "--clip 0", "--clip -5",
        "--clip 150", "--dewow -3", "--tpow 50", "--tpow -1", "--agc -2"}) {
    EXPECT_EQ(RunCli("radargram " + kRealFile.string() + " " + option + out), 2) << option;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  // The format is the extension's: a PNG is never written under another name.
  EXPECT_EQ(RunCli("radargram " + kRealFile.string() + " --out " + (dir / "x.jpg").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "x.jpg"));
}

TEST(RadargramCli, AFileCutShortShowsItsWholeScans) {
  const fs::path dir = testing::TempDir("radargram_cut");
  std::string bytes = core::ReadTextFile(kRealFile).value();
  bytes.resize(bytes.size() - 300);  // the copy stopped inside the last scan
  ASSERT_TRUE(core::WriteTextFile(dir / "cut.dzt", bytes).ok());
  const std::string cmd = std::string(TRISENSE_CLI) + " radargram " + (dir / "cut.dzt").string() +
                          " --out " + (dir / "cut.png").string() + " 2>" + (dir / "err").string();
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
  const std::string err = core::ReadTextFile(dir / "err").value();
  EXPECT_NE(err.find("warning: " + (dir / "cut.dzt").string() + ": the last scan is cut short"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("1039 scans"), std::string::npos) << err;
  EXPECT_EQ(core::ReadPng(dir / "cut.png").value().width, 1039 + 140);
}

}  // namespace
}  // namespace trisense::eval
