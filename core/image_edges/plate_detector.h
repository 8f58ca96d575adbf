#pragma once
// The plates' black/red tops in one image (paper IV-B.2): pixels of either
// catalogue colour (by chroma and relative brightness), cleaned of thin dark lines (cracks) and
// small blobs, grouped into regions with both colours. For each region: its outline's straight
// sides (lines fitted to the undistorted boundary, so sub-pixel), the corners where two real sides
// meet (not the image border), and on each side with both corners in view, the points where the
// checker's colour changes along it (points that can be found again in other images).

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"
#include "core/io/rig.h"

namespace trisense::core {

struct PlateSighting {
  // Corners in undistorted normalised coordinates, in order around the
  // outline; a corner hidden by the image border is absent (valid false).
  std::vector<Eigen::Vector2d> corners;
  std::vector<bool> corner_valid;
  // For side i (corner i to corner i+1, both valid): the checker's colour
  // changes, as fractions along the side in (0, 1), and their normalised points.
  std::vector<std::vector<double>> junction_fraction;
  std::vector<std::vector<Eigen::Vector2d>> junctions;
};

// A pixel is the plates' red where its chroma (red over the larger of green
// and blue) is at least red_chroma_share of the catalogue red's, and their
// black where it is darker than black_level_share of the frame's median
// brightness without being red: both relative, so they hold under a shadow,
// a gain change, vignetting, faded paint and glare up to a point.
struct PlateDetectorOptions {
  double red_chroma_share = 0.4;
  double black_level_share = 0.55;
  double min_area_px = 1500.0;
  double min_colour_share = 0.2;  // each colour covers at least this share of a region
  // Each side moved to where the light across it is half-way between the
  // plate's and the deck's (false: the paint masks' outline, which the
  // thresholds place inside the plate).
  bool refine_edges = true;
  // A side's checker changes are looked for only where its strip's red and
  // black levels (10th and 90th percentiles) differ by this many grey levels.
  double junction_min_contrast = 40.0;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"red_chroma_share", "", "red: chroma (R - max(G, B)) over the catalogue red's, at least",
       0.01, 1.0},
      o.red_chroma_share);
    v({"black_level_share", "", "black: brightness (max(R, G, B)) over the frame's median, at most",
       0.01, 1.0},
      o.black_level_share);
    v({"min_area_px", "px^2", "smallest plate region (at 640 px wide; scales with its square)", 10,
       1e7},
      o.min_area_px);
    v({"min_colour_share", "", "share of a region each top colour covers at least", 0.0, 0.5},
      o.min_colour_share);
    v({"refine_edges", "",
       "each side where the linear light across it is half-way between plate and deck"},
      o.refine_edges);
    v({"junction_min_contrast", "grey levels",
       "red-black contrast along a side below which it has no checker changes", 0, 255},
      o.junction_min_contrast);
  }
  Status Check() const { return CheckOptions(*this); }
};

// The same sighting through another lens model: each point distorted by
// `from` and undistorted by `to` (the VO's refined lens).
void Relens(PlateSighting& sighting, const CameraModel& from, const CameraModel& to);

// `regions` (optional): the image's pixels on the plates found (CV_8U, 255).
std::vector<PlateSighting> DetectPlates(const cv::Mat& bgr, const CameraModel& camera,
                                        const LandmarkCatalogue& catalogue,
                                        const PlateDetectorOptions& options = {},
                                        cv::Mat* regions = nullptr);

}  // namespace trisense::core
