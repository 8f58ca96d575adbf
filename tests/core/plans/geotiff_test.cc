// The plans' GeoTIFFs read back with GDAL: size, origin, spacing, the local
// coordinate system, the bands and their no-data; a failed write leaves
// nothing behind.
#include "core/plans/geotiff.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "tests/test_util.h"

namespace trisense::core {
namespace {

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
std::unique_ptr<GDALDataset, Closer> Open(const std::filesystem::path& p) {
  GDALAllRegister();
  return std::unique_ptr<GDALDataset, Closer>(
      static_cast<GDALDataset*>(GDALOpen(p.c_str(), GA_ReadOnly)));
}

PlanRaster Raster() {
  PlanRaster r;
  r.width = 37;
  r.height = 11;
  r.min_x_m = -1.25;
  r.max_y_m = 0.75;
  r.px_m = 0.0025;
  r.description = "test plan";
  return r;
}

TEST(GeoTiff, RgbReadsBackWithItsGeoreference) {
  const auto dir = testing::TempDir("geotiff_rgb");
  const PlanRaster r = Raster();
  std::vector<std::uint8_t> rgb(3 * r.width * r.height), covered(r.width * r.height);
  for (int k = 0; k < r.width * r.height; ++k) {
    rgb[3 * k] = static_cast<std::uint8_t>(k % 251);
    rgb[3 * k + 1] = 7;
    rgb[3 * k + 2] = 200;
    covered[k] = k % 3 != 0;
  }
  ASSERT_TRUE(WriteGeoTiffRgb(dir / "s.tif", r, rgb, covered).ok());
  auto d = Open(dir / "s.tif");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->GetRasterXSize(), r.width);
  EXPECT_EQ(d->GetRasterYSize(), r.height);
  ASSERT_EQ(d->GetRasterCount(), 4);
  double t[6];
  ASSERT_EQ(d->GetGeoTransform(t), CE_None);
  EXPECT_DOUBLE_EQ(t[0], r.min_x_m);
  EXPECT_DOUBLE_EQ(t[1], r.px_m);
  EXPECT_DOUBLE_EQ(t[2], 0.0);
  EXPECT_DOUBLE_EQ(t[3], r.max_y_m);
  EXPECT_DOUBLE_EQ(t[4], 0.0);
  EXPECT_DOUBLE_EQ(t[5], -r.px_m);
  const OGRSpatialReference* srs = d->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  EXPECT_TRUE(srs->IsLocal());
  EXPECT_DOUBLE_EQ(srs->GetLinearUnits(), 1.0);
  EXPECT_EQ(d->GetRasterBand(4)->GetColorInterpretation(), GCI_AlphaBand);
  // Pixel (5, 2): its red, and its alpha from `covered`.
  const int k = 2 * r.width + 5;
  std::uint8_t red = 0, alpha = 0;
  ASSERT_EQ(d->GetRasterBand(1)->RasterIO(GF_Read, 5, 2, 1, 1, &red, 1, 1, GDT_Byte, 0, 0),
            CE_None);
  ASSERT_EQ(d->GetRasterBand(4)->RasterIO(GF_Read, 5, 2, 1, 1, &alpha, 1, 1, GDT_Byte, 0, 0),
            CE_None);
  EXPECT_EQ(red, rgb[3 * k]);
  EXPECT_EQ(alpha, covered[k] ? 255 : 0);
  EXPECT_STREQ(d->GetMetadataItem("TIFFTAG_IMAGEDESCRIPTION"), "test plan");
}

TEST(GeoTiff, FloatKeepsItsNoData) {
  const auto dir = testing::TempDir("geotiff_float");
  const PlanRaster r = Raster();
  std::vector<float> v(r.width * r.height);
  for (size_t k = 0; k < v.size(); ++k)
    v[k] = k % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.5f * k;
  ASSERT_TRUE(WriteGeoTiffFloat(dir / "g.tif", r, v).ok());
  auto d = Open(dir / "g.tif");
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->GetRasterCount(), 1);
  int has = 0;
  EXPECT_TRUE(std::isnan(d->GetRasterBand(1)->GetNoDataValue(&has)));
  EXPECT_TRUE(has);
  std::vector<float> back(v.size());
  ASSERT_EQ(d->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, r.width, r.height, back.data(), r.width,
                                          r.height, GDT_Float32, 0, 0),
            CE_None);
  for (size_t k = 0; k < v.size(); ++k) {
    if (std::isnan(v[k])) {
      EXPECT_TRUE(std::isnan(back[k]));
    } else {
      EXPECT_EQ(back[k], v[k]);
    }
  }
}

TEST(GeoTiff, BadInputIsOneLineAndLeavesNothing) {
  const auto dir = testing::TempDir("geotiff_bad");
  PlanRaster r = Raster();
  const Status short_data = WriteGeoTiffFloat(dir / "g.tif", r, std::vector<float>(3));
  EXPECT_FALSE(short_data.ok());
  EXPECT_NE(short_data.message().find("g.tif"), std::string::npos);
  const Status missing =
      WriteGeoTiffFloat(dir / "no" / "such" / "g.tif", r, std::vector<float>(r.width * r.height));
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(missing.message().find('\n'), std::string::npos);
  r.width = 0;
  EXPECT_FALSE(WriteGeoTiffRgb(dir / "s.tif", r, {}, {}).ok());
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace trisense::core
