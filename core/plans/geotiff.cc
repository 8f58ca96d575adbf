#include "core/plans/geotiff.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/io/file_util.h"

namespace trisense::core {

namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

// A new GTiff at a temporary name beside `path`, georeferenced; bands of `type`.
Expected<DatasetPtr> Create(const std::filesystem::path& tmp, const PlanRaster& r, int bands,
                            GDALDataType type) {
  if (r.width <= 0 || r.height <= 0 || !(r.px_m > 0.0))
    return Status::Error(tmp.string() + ": an empty plan (" + std::to_string(r.width) + " x " +
                         std::to_string(r.height) + " pixels)");
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (driver == nullptr) return Status::Error("GDAL has no GTiff driver");
  char** options = nullptr;
  options = CSLSetNameValue(options, "COMPRESS", "DEFLATE");
  options = CSLSetNameValue(options, "TILED", "YES");
  if (bands == 4) options = CSLSetNameValue(options, "ALPHA", "YES");
  DatasetPtr d(driver->Create(tmp.c_str(), r.width, r.height, bands, type, options));
  CSLDestroy(options);
  if (!d) return Status::Error(tmp.string() + ": GDAL cannot create it: " + CPLGetLastErrorMsg());
  double transform[6] = {r.min_x_m, r.px_m, 0.0, r.max_y_m, 0.0, -r.px_m};
  d->SetGeoTransform(transform);
  d->SetProjection(PlanWkt("trisense deck plan frame P").c_str());
  if (!r.description.empty()) d->SetMetadataItem("TIFFTAG_IMAGEDESCRIPTION", r.description.c_str());
  return Expected<DatasetPtr>(std::move(d));
}

// Closes the dataset and moves it to its name; nothing is left on failure.
Status Finish(DatasetPtr d, const std::filesystem::path& tmp, const std::filesystem::path& path) {
  d.reset();
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Status::Error(path.string() + ": cannot write it");
  }
  return Status::Ok();
}

Status WriteBand(GDALDataset* d, int band, GDALDataType type, const void* data, int pixel_bytes,
                 int line_bytes, const std::filesystem::path& tmp) {
  const CPLErr e = d->GetRasterBand(band)->RasterIO(
      GF_Write, 0, 0, d->GetRasterXSize(), d->GetRasterYSize(), const_cast<void*>(data),
      d->GetRasterXSize(), d->GetRasterYSize(), type, pixel_bytes, line_bytes);
  if (e != CE_None) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return Status::Error(tmp.string() + ": GDAL cannot write band " + std::to_string(band) + ": " +
                         CPLGetLastErrorMsg());
  }
  return Status::Ok();
}

}  // namespace

std::string PlanWkt(const std::string& name) {
  OGRSpatialReference srs;
  srs.SetLocalCS(name.c_str());
  srs.SetLinearUnits(SRS_UL_METER, 1.0);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt != nullptr ? wkt : "";
  CPLFree(wkt);
  return out;
}

Status WriteGeoTiffRgb(const std::filesystem::path& path, const PlanRaster& raster,
                       const std::vector<std::uint8_t>& rgb,
                       const std::vector<std::uint8_t>& covered) {
  const size_t n = static_cast<size_t>(raster.width) * raster.height;
  if (rgb.size() != 3 * n || covered.size() != n)
    return Status::Error(path.string() + ": the plan's pixels do not fill its size");
  const std::filesystem::path tmp = path.string() + ".part";
  Expected<DatasetPtr> d = Create(tmp, raster, 4, GDT_Byte);
  if (!d.ok()) return d.status();
  for (int c = 0; c < 3; ++c) {
    const Status s = WriteBand(d->get(), c + 1, GDT_Byte, rgb.data() + c, 3, 3 * raster.width, tmp);
    if (!s.ok()) return s;
  }
  std::vector<std::uint8_t> alpha(n);
  for (size_t k = 0; k < n; ++k) alpha[k] = covered[k] ? 255 : 0;
  const Status s = WriteBand(d->get(), 4, GDT_Byte, alpha.data(), 1, raster.width, tmp);
  if (!s.ok()) return s;
  (*d)->GetRasterBand(4)->SetColorInterpretation(GCI_AlphaBand);
  return Finish(std::move(*d), tmp, path);
}

Status WriteGeoTiffFloat(const std::filesystem::path& path, const PlanRaster& raster,
                         const std::vector<float>& values) {
  if (values.size() != static_cast<size_t>(raster.width) * raster.height)
    return Status::Error(path.string() + ": the plan's pixels do not fill its size");
  const std::filesystem::path tmp = path.string() + ".part";
  Expected<DatasetPtr> d = Create(tmp, raster, 1, GDT_Float32);
  if (!d.ok()) return d.status();
  (*d)->GetRasterBand(1)->SetNoDataValue(std::numeric_limits<double>::quiet_NaN());
  const Status s = WriteBand(d->get(), 1, GDT_Float32, values.data(), 4, 4 * raster.width, tmp);
  if (!s.ok()) return s;
  return Finish(std::move(*d), tmp, path);
}

}  // namespace trisense::core
