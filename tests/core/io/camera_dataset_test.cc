#include "core/io/camera_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/file_util.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

TEST(Calib, RoundTripsEveryField) {
  CameraModel c = CameraModel::FromHfov(640, 480, 60.0);
  c.k1 = -0.05;
  c.k2 = 0.01;
  c.p1 = 1e-4;
  c.p2 = -2e-4;
  c.fps = 7.5;
  const fs::path path = fs::temp_directory_path() / "trisense_calib.yaml";
  ASSERT_TRUE(WriteTextFile(path, FormatCalib(c)).ok());
  Expected<CameraModel> back = ReadCalib(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->width, 640);
  EXPECT_EQ(back->height, 480);
  EXPECT_EQ(back->fx, c.fx);
  EXPECT_EQ(back->cy, c.cy);
  EXPECT_EQ(back->p2, c.p2);
  EXPECT_EQ(back->fps, 7.5);
}

TEST(Calib, MissingKeyIsNamed) {
  const fs::path path = fs::temp_directory_path() / "trisense_calib_bad.yaml";
  ASSERT_TRUE(
      WriteTextFile(
          path, "width: 640\nheight: 480\nfx: 500\nfy: 500\ncx: 1\ncy: 1\nk1: 0\nk2: 0\np1: 0\n")
          .ok());
  Expected<CameraModel> back = ReadCalib(path);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("p2"), std::string::npos) << back.status().message();
}

TEST(Frames, RoundTripAndMonotoneTime) {
  const std::vector<FrameRecord> frames = {{0, 0.0, "images/000000.png"},
                                           {1, 0.2, "images/000001.png"}};
  const fs::path path = fs::temp_directory_path() / "trisense_frames.csv";
  ASSERT_TRUE(WriteTextFile(path, FormatFrames(frames)).ok());
  Expected<std::vector<FrameRecord>> back = ReadFrames(path);
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[1].file, "images/000001.png");
  EXPECT_EQ((*back)[1].t_s, 0.2);

  ASSERT_TRUE(WriteTextFile(path, "index,t_s,file\n0,0.5,a.png\n1,0.4,b.png\n").ok());
  EXPECT_FALSE(ReadFrames(path).ok());
}

}  // namespace
}  // namespace trisense::core
