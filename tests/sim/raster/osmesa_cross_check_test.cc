// Cross-check of the Embree ray caster against an independent OSMesa
// rasteriser of the same world: same camera (distortion-free), same pose.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sim/camera/renderer.h"
#include "sim/dataset/simulate.h"
#include "sim/raster/osmesa_rasterizer.h"
#include "sim/trajectory/cart_motion.h"

namespace trisense::sim {
namespace {

struct Pair {
  cv::Mat embree, osmesa;  // RGB
  std::vector<float> embree_coverage, osmesa_coverage;
  core::CameraModel camera;
};

Pair RenderBoth(double path_length_m) {
  // The idealised world: the rasteriser draws no shadow, blur or vignetting.
  core::Expected<Scenario> loaded =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml",
                   {{"camera.k1", "0"}, {"camera.k2", "0"}});
  const Scenario s = Idealised(loaded.value());
  const World world(s);
  const CartMotion motion(s);
  Pair p;
  p.camera = ScenarioCamera(s);
  const core::Rigid3d pose = motion.DeckFromCamera(motion.TimeAtPathLength(path_length_m));
  const CameraRenderer embree(world, p.camera, 4);
  OsmesaRasterizer osmesa(world, p.camera, 4);
  const core::ImageRgb8 a = embree.Render(pose, 0.0, 0, 0);
  const core::ImageRgb8 b = osmesa.Render(pose);
  p.embree = cv::Mat(a.height, a.width, CV_8UC3, const_cast<std::uint8_t*>(a.data.data())).clone();
  p.osmesa = cv::Mat(b.height, b.width, CV_8UC3, const_cast<std::uint8_t*>(b.data.data())).clone();
  p.embree_coverage = embree.PlateTopCoverage(pose);
  p.osmesa_coverage = osmesa.PlateTopCoverage(pose);
  return p;
}

// Intersection over union of the plate-top masks (pixels more than half covered).
double PlateIou(const Pair& p) {
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < p.embree_coverage.size(); ++i) {
    const bool a = p.embree_coverage[i] > 0.5f;
    const bool b = p.osmesa_coverage[i] > 0.5f;
    inter += a && b;
    uni += a || b;
  }
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

TEST(OsmesaCrossCheck, PlateMasksAgree) {
  // The first plate (x 0.9 to 1.5 m) in the middle of the view, then half out of it.
  for (double s : {0.9, 1.65}) {
    const Pair p = RenderBoth(s);
    size_t plate_pixels = 0;
    for (float c : p.osmesa_coverage) plate_pixels += c > 0.5f;
    ASSERT_GT(plate_pixels, 5000u) << "no plate in view at s = " << s;
    const double iou = PlateIou(p);
    std::cout << "s = " << s << " m: plate-mask IoU " << iou << " over " << plate_pixels
              << " pixels\n";
    EXPECT_GE(iou, 0.98);
  }
}

// Bound on the image difference after a Gaussian blur (sigma 1.5 px). The two
// renderers differ by construction in: texture sampling (OSMesa reads a
// 4096^2 texture, 0.4 mm texels, through mipmaps; Embree evaluates the
// procedural texture per sample), averaging the 4 x 4 samples in sRGB rather
// than in linear light (up to about 2 DN where the texture has most contrast,
// more on black/red borders), and sub-pixel coverage rules at edges. After the
// blur these stay within a mean of 1 DN and a 99th percentile of 6 DN (measured:
// mean 0.34, p99 2). A geometry error of one pixel is well outside the bound:
// the second half of the test shifts one image by a pixel and checks that the
// bound then fails.
TEST(OsmesaCrossCheck, BlurredImagesAgree) {
  const Pair p = RenderBoth(0.9);
  cv::Mat a, b, diff;
  cv::GaussianBlur(p.embree, a, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(p.osmesa, b, cv::Size(0, 0), 1.5);
  cv::absdiff(a, b, diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_RGB2GRAY);
  const double mean = cv::mean(diff)[0] / 3 + cv::mean(diff)[1] / 3 + cv::mean(diff)[2] / 3;
  std::vector<std::uint8_t> values(grey.begin<std::uint8_t>(), grey.end<std::uint8_t>());
  std::sort(values.begin(), values.end());
  const int p99 = values[values.size() * 99 / 100];
  std::cout << "blurred |Embree - OSMesa|: mean " << mean << " DN, p99 " << p99 << " DN\n";
  EXPECT_LT(mean, 1.0);
  EXPECT_LE(p99, 6);

  // The same bound fails when the geometry is off by one pixel, so it can fail.
  cv::Mat shifted;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 1.0, 0, 1, 0);
  cv::warpAffine(p.osmesa, shifted, m, p.osmesa.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::GaussianBlur(shifted, b, cv::Size(0, 0), 1.5);
  cv::absdiff(a, b, diff);
  cv::cvtColor(diff, grey, cv::COLOR_RGB2GRAY);
  std::vector<std::uint8_t> shifted_values(grey.begin<std::uint8_t>(), grey.end<std::uint8_t>());
  std::sort(shifted_values.begin(), shifted_values.end());
  EXPECT_GT(shifted_values[shifted_values.size() * 99 / 100], 6);
}

}  // namespace
}  // namespace trisense::sim
