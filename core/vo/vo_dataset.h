#pragma once
// Visual odometry over a dataset folder (camera/calib.yaml, frames.csv and
// the images), and its results as files: the trajectory in TUM format
// (T_W_from_cam, W = first camera, camera timestamps) and the map points.

#include <filesystem>
#include <functional>

#include <opencv2/core/mat.hpp>

#include "core/io/held_images.h"
#include "core/io/status.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

using FrameProgressFn = std::function<void(size_t done, size_t total)>;
// Called with each frame's colour image (BGR) as it is read, by its position
// in frames.csv: a caller that needs the images too reads each file once. It
// may return a mask of what stands off the deck's surface (the plates it
// found there; VisualOdometry::AddFrame), or an empty one.
using FrameImageFn = std::function<cv::Mat(size_t frame, const cv::Mat& bgr)>;

// `held`: images taken from memory instead of their PNG files (a file not
// held is read).
Expected<VoResult> RunVisualOdometry(const std::filesystem::path& dataset, const VoOptions& options,
                                     const FrameProgressFn& progress = {},
                                     const FrameImageFn& on_image = {},
                                     const HeldImages* held = nullptr);

// Frame `file` (frames.csv's name) of `camera_dir` in colour (BGR), as
// cv::imread reads its PNG: from `held` if it holds it, else from the file.
Expected<cv::Mat> ReadFrameBgr(const std::filesystem::path& camera_dir, const std::string& file,
                               const HeldImages* held = nullptr);

// The grey that reading a PNG in grey gives, from its colour read (BGR):
// libpng's RGB-to-grey at Rec. 601's weights 0.299, 0.587 in 15-bit fixed
// point, each truncated, blue the rest, the sum truncated (cv::cvtColor
// rounds and differs by 1 in half the pixels). The VO reads each file once,
// in colour, and sees the same grey as when it read it in grey.
cv::Mat GreyOfBgr(const cv::Mat& bgr);

// The frames with a pose, as world_from_camera.
Status WriteVoTrajectory(const std::filesystem::path& path, const VoResult& result);
// Every frame: index,t_s,status,keyframe,observations.
Status WriteVoFrames(const std::filesystem::path& path, const VoResult& result);

}  // namespace trisense::core
