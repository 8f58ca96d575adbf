#pragma once
// The deck's surface as one image in the plan frame: every plan pixel's
// point on the fused deck surface (HeightField) is projected into the frames
// that see it, with each frame's fused pose and the refined lens, and their
// colours are blended, each weighed by (1 - (r / r_corner)^2)^6 of its
// image radius r (none beyond 0.8 r_corner): the image whose centre is nearest dominates, and the
// seams are feathered.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry/camera_model.h"
#include "core/io/camera_dataset.h"
#include "core/io/held_images.h"
#include "core/io/image.h"
#include "core/io/tum.h"
#include "core/plans/height_field.h"
#include "core/plans/plan_frame.h"

namespace trisense::core {

struct MosaicFrame {
  int index = 0;           // frames.csv's index
  std::string file;        // frames.csv's name, under camera/
  Rigid3d cam_from_plan;   // its fused pose
  Eigen::Vector2d centre;  // the camera centre in P (x, y)
};

struct Mosaic {
  ImageRgb8 image;
  std::vector<std::uint8_t> covered;  // per pixel: 1 where a frame saw it
};

// The frames with a fused pose (matched by timestamp, to 1 us), posed in P.
std::vector<MosaicFrame> MosaicFrames(const std::vector<FrameRecord>& frames,
                                      const std::vector<StampedPose>& world_from_cam,
                                      const PlanFrame& plan);

// How far from its nadir a frame sees the deck: its image corner's reach at
// the frames' median height above `deck`.
double FrameReachM(const std::vector<MosaicFrame>& frames, const CameraModel& camera,
                   const HeightField& deck);

// The plan of `extent` at `px_m` per pixel (row 0 at max_y); the images are
// read from `camera_dir` (or taken from `held`), each once.
Expected<Mosaic> Orthomosaic(const std::filesystem::path& camera_dir,
                             const std::vector<MosaicFrame>& frames, const CameraModel& camera,
                             const HeightField& deck, const PlanExtent& extent, double px_m,
                             const HeldImages* held = nullptr);

}  // namespace trisense::core
