#pragma once
// Plans as GeoTIFFs (GDAL's GTiff driver) in a local engineering coordinate
// system: the plan frame P in metres (LOCAL_CS, x east, y north), the
// geotransform's origin the top-left pixel's outer corner, rows running
// towards -y. gdalinfo and QGIS read their size, spacing and origin.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::core {

struct PlanRaster {
  int width = 0, height = 0;
  double min_x_m = 0.0, max_y_m = 0.0;  // the top-left pixel's outer corner, metres in P
  double px_m = 0.0;                    // pixel spacing, metres
  std::string description;              // written as the file's TIFFTAG_IMAGEDESCRIPTION
};

// An 8-bit RGB plan (3 bands, pixel-interleaved rgb) with an alpha band:
// 255 where `covered`, 0 elsewhere.
Status WriteGeoTiffRgb(const std::filesystem::path& path, const PlanRaster& raster,
                       const std::vector<std::uint8_t>& rgb,
                       const std::vector<std::uint8_t>& covered);
// A one-band float plan; NaN is its no-data value.
Status WriteGeoTiffFloat(const std::filesystem::path& path, const PlanRaster& raster,
                         const std::vector<float>& values);

// The WKT of P: a LOCAL_CS named `name`, in metres.
std::string PlanWkt(const std::string& name);

}  // namespace trisense::core
