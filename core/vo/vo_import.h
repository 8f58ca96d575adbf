#pragma once
// An external SLAM result (ORB-SLAM3 or another) in place of trisense's own
// visual odometry. A folder with:
//   trajectory.tum     T_W_from_cam per frame (TUM), stamped with the dataset's camera clock
//   points.csv         id,x,y,z                       (optional) map points in W
//   observations.csv   frame,point,u_px,v_px          (optional) distorted pixel of a point in a
//   frame
// Frames are matched to frames.csv by timestamp (within 1 ms); frames the
// trajectory leaves out are lost. Without observations the fusion has no
// reprojection term and keeps the imported relative poses instead.

#include <filesystem>

#include "core/geometry/camera_model.h"
#include "core/io/camera_dataset.h"
#include "core/io/status.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

Expected<VoResult> ImportVisualOdometry(const std::filesystem::path& folder,
                                        const CameraModel& camera,
                                        const std::vector<FrameRecord>& frames);

}  // namespace trisense::core
