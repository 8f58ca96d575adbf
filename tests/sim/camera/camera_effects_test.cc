// The camera's field effects, each against the geometry it follows: the
// rolling shutter's skew, the defocus blur, the shadow's penumbra.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/camera/cart_shadow.h"
#include "sim/camera/renderer.h"
#include "sim/dataset/simulate.h"

namespace trisense::sim {
namespace {

// A camera looking straight down (image right = deck -y, image down = deck
// -x) at (x, y) from height h.
core::Rigid3d Down(double x, double y, double h) {
  Eigen::Matrix3d down;
  down << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  return core::Rigid3d(down, Eigen::Vector3d(x, y, h));
}

Scenario OnePlate() {
  core::Expected<Scenario> s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml",
                   {{"camera.width_px", "320"}, {"camera.height_px", "240"}});
  return Idealised(s.value());
}

// Sub-pixel column of the bright-to-dark step along row v within 40 px of
// the image's middle (the plate's long side, which runs along the image's
// columns here), by the centroid of the brightness gradient.
double EdgeColumn(const core::ImageRgb8& img, int v) {
  double sum = 0.0, weight = 0.0;
  for (int u = img.width / 2 - 40; u < img.width / 2 + 40; ++u) {
    const double g = std::abs(img.Pixel(u, v)[1] - img.Pixel(u - 1, v)[1]);
    if (g < 60) continue;
    sum += g * (u - 0.5);
    weight += g;
  }
  return weight > 0 ? sum / weight : -1.0;
}

// A rolling shutter exposes row v later than row 0 by v / H of the readout:
// a camera moving across the rows at v m/s from height h sees a vertical
// edge skewed by v t_readout f / h px between the first and last row.
TEST(CameraEffects, RollingShutterSkewsAVerticalEdgeByTheMotionDuringTheReadout) {
  const Scenario s = OnePlate();
  const World world(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const CameraRenderer renderer(world, camera, 2);
  const Plate& plate = world.plates()[0];
  // Over the plate's side at v = +w/2 (a line along deck x: an image column).
  const double h = 1.0, speed = 0.4, readout = 0.03;
  const double y_edge = plate.center_m.y() + 0.5 * plate.width_m;
  const core::Rigid3d still = Down(plate.center_m.x(), y_edge, h);
  const auto at = [&](int v) {
    // Moving along deck -y (image right) during the readout.
    const double t = readout * ((v + 0.5) / camera.height - 0.5);
    return std::vector<core::Rigid3d>{Down(plate.center_m.x(), y_edge - speed * t, h)};
  };
  const core::ImageRgb8 global = renderer.Render(still, 0.0, 1, 1);
  const core::ImageRgb8 rolling = renderer.Render(CameraRenderer::RowExposure(at), 0.0, 1, 1);
  const int top = 50, bottom = camera.height - 51;  // within the plate's 0.6 m length
  const double global_skew = EdgeColumn(global, bottom) - EdgeColumn(global, top);
  const double skew = EdgeColumn(rolling, bottom) - EdgeColumn(rolling, top);
  const double expected = speed * readout * (bottom - top) / camera.height * camera.fx / h;
  ASSERT_GT(EdgeColumn(global, top), 0.0);
  EXPECT_NEAR(global_skew, 0.0, 0.15);
  // The camera moves to image right, so later rows see the edge further left.
  EXPECT_NEAR(skew, -expected, 0.1 * expected + 0.15) << "expected " << -expected << " px";
}

// Defocus spreads an edge's step: its 10-90 % rise grows to about 2.56
// sigma of the blur (a Gaussian's), and the mean light stays.
TEST(CameraEffects, DefocusWidensAnEdgeByItsGaussian) {
  const Scenario s = OnePlate();
  const World world(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const Plate& plate = world.plates()[0];
  const core::Rigid3d pose =
      Down(plate.center_m.x(), plate.center_m.y() + 0.5 * plate.width_m, 1.0);
  const core::ImageRgb8 sharp_image = CameraRenderer(world, camera, 2).Render(pose, 0.0, 1, 1);
  // The edge's column, from the sharp image (a blurred step's gradient is
  // below EdgeColumn's threshold).
  const int c = static_cast<int>(std::lround(EdgeColumn(sharp_image, 120)));
  ASSERT_GT(c, 0);
  const auto rise = [&](const core::ImageRgb8& img) {
    // Mean profile across the edge over the middle rows, in DN.
    std::vector<double> p(img.width, 0.0);
    for (int v = 100; v < 140; ++v)
      for (int u = 0; u < img.width; ++u) p[u] += img.Pixel(u, v)[1] / 40.0;
    // Bright deck on the left, the dark plate on the right: the share of the
    // step left at each column.
    const double deck = p[c - 12], top = p[c + 12];
    const auto share = [&](int u) { return (p[u] - top) / (deck - top); };
    // The columns (interpolated) where the share falls through 0.9 and 0.1.
    const auto through = [&](double level) {
      for (int u = c - 12; u < c + 12; ++u) {
        if (share(u) >= level && share(u + 1) < level)
          return u + (share(u) - level) / (share(u) - share(u + 1));
      }
      return static_cast<double>(c);
    };
    return through(0.1) - through(0.9);
  };
  const double sharp = rise(sharp_image);
  const double sigma = 2.0;
  const core::ImageRgb8 soft = CameraRenderer(world, camera, 2, 0.0, sigma).Render(pose, 0.0, 1, 1);
  EXPECT_LE(sharp, 3.0);
  EXPECT_NEAR(rise(soft), std::hypot(2.56 * sigma, sharp), 0.6);
}

// The sun is a disc of 0.53 degrees: a caster at height z blurs its
// shadow's edge over 2 R z / sin(elevation) across the sun's direction.
TEST(CameraEffects, ShadowEdgesHaveThePenumbraOfTheSunsDisc) {
  LightingConfig lighting;
  lighting.cart_shadow = 0.6;
  lighting.sun_elevation_deg = 60.0;
  lighting.sun_azimuth_deg = 90.0;  // the sun towards +y: shadows fall towards -y
  const double h = 1.2;
  // Camera heading +x (image up), so the cart frame is the deck frame.
  Eigen::Matrix3d r;
  r << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const core::Rigid3d pose(r, Eigen::Vector3d(0.0, 0.0, h));
  const int n = 256;
  std::vector<CartShadow> discs;
  for (int i = 0; i < n; ++i) discs.emplace_back(lighting, pose, SunDiscOffset(i, n));
  // Across the shadow of the camera head (x in [-0.06, 0.06], caster heights
  // h to h + 0.1), at x = 0: the share of the disc's points that shadow each y.
  const double elevation = 60.0 * M_PI / 180.0;
  const double shift = (h + 0.1) / std::tan(elevation);  // the head's top edge falls here
  std::vector<double> ys, cover;
  for (double y = -shift - 0.06 - 0.03; y < -shift - 0.06 + 0.03; y += 0.0005) {
    int in = 0;
    for (const CartShadow& c : discs)
      in += c.Contains(0.0f, static_cast<float>(y), CartShadow::kAllCasters);
    ys.push_back(y);
    cover.push_back(static_cast<double>(in) / n);
  }
  // Along the sun's azimuth a caster at z moves z / sin^2(e) per radian of
  // elevation: the far edge's penumbra is 2 R (h + 0.1) / sin^2(e) wide.
  double first = 0, last = 0;
  for (size_t i = 0; i < ys.size(); ++i) {
    if (cover[i] > 0.0 && first == 0) first = ys[i];
    if (cover[i] < 1.0 && cover[i] > 0.0) last = ys[i];
  }
  const double width = 2.0 * kSunRadiusRad * (h + 0.1) / std::pow(std::sin(elevation), 2);
  EXPECT_NEAR(last - first, width, 0.25 * width) << "penumbra " << last - first << " m";
  EXPECT_GT(width, 0.01);
  // The point at the middle of the penumbra is half in shadow.
  const double mid = 0.5 * (first + last);
  int in = 0;
  for (const CartShadow& c : discs)
    in += c.Contains(0.0f, static_cast<float>(mid), CartShadow::kAllCasters);
  EXPECT_NEAR(static_cast<double>(in) / n, 0.5, 0.15);
}

}  // namespace
}  // namespace trisense::sim
