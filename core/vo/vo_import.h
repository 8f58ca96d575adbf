#pragma once
// An external SLAM result in place of trisense's own visual odometry, from
// a folder in one of these shapes (recognised by the files in it):
//   trisense:     trajectory.tum     T_W_from_cam per frame (TUM)
//                 points.csv         id,x,y,z                (optional) map points in W
//                 observations.csv   frame,point,u_px,v_px   (optional) distorted pixels
//   ORB-SLAM3:    CameraTrajectory.txt (every frame) or KeyFrameTrajectory.txt (TUM)
//   stella_vslam: frame_trajectory.txt or keyframe_trajectory.txt (TUM) and,
//                 optionally, its map database (map.db or the folder's one *.db,
//                 core/io/stella_map.h): keyframes' observations and landmarks
// Poses are matched to frames.csv by timestamp (within 1 ms), so the system
// must be given the dataset's camera clock; frames without a pose before the
// first are not initialised, after it lost. Frames without observations are
// held in eq. (10) by their imported relative poses; without any map the
// deck plane comes from features triangulated with the poses.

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
