#include "core/vo/vo_dataset.h"

#include <opencv2/imgcodecs.hpp>

#include "core/io/camera_dataset.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"

namespace trisense::core {

namespace fs = std::filesystem;

Expected<VoResult> RunVisualOdometry(const fs::path& dataset, const VoOptions& options,
                                     const FrameProgressFn& progress) {
  Expected<CameraModel> camera = ReadCalib(dataset / "camera" / "calib.yaml");
  if (!camera.ok()) return camera.status();
  Expected<std::vector<FrameRecord>> frames = ReadFrames(dataset / "camera" / "frames.csv");
  if (!frames.ok()) return frames.status();
  if (frames->size() < 2)
    return Status::Error((dataset / "camera" / "frames.csv").string() + ": fewer than two frames");
  VisualOdometry vo(*camera, options);
  for (size_t i = 0; i < frames->size(); ++i) {
    const FrameRecord& f = (*frames)[i];
    const fs::path image = dataset / "camera" / f.file;
    const cv::Mat gray = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
    if (gray.empty()) return Status::Error(image.string() + ": cannot read image");
    if (gray.cols != camera->width || gray.rows != camera->height) {
      return Status::Error(image.string() + ": image is " + std::to_string(gray.cols) + "x" +
                           std::to_string(gray.rows) + ", calib.yaml says " +
                           std::to_string(camera->width) + "x" + std::to_string(camera->height));
    }
    vo.AddFrame(f.index, f.t_s, gray);
    if (progress) progress(i + 1, frames->size());
  }
  return vo.Finish();
}

Status WriteVoTrajectory(const fs::path& path, const VoResult& result) {
  std::vector<StampedPose> poses;
  for (const FrameResult& f : result.frames) {
    if (f.has_pose()) poses.push_back({f.t_s, f.cam_from_world.Inverse()});
  }
  return WriteTum(path, poses);
}

Status WriteVoFrames(const fs::path& path, const VoResult& result) {
  CsvWriter csv({"index", "t_s", "status", "keyframe", "observations"});
  for (const FrameResult& f : result.frames) {
    csv.Add(f.index)
        .Add(f.t_s)
        .Add(std::string(ToString(f.status)))
        .Add(f.keyframe ? 1 : 0)
        .Add(f.observations.size());
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

}  // namespace trisense::core
