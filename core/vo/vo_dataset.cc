#include "core/vo/vo_dataset.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/camera_dataset.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"

namespace trisense::core {

namespace fs = std::filesystem;

cv::Mat GreyOfBgr(const cv::Mat& bgr) {
  cv::Mat grey(bgr.rows, bgr.cols, CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* in = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = grey.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, in += 3)
      out[x] = static_cast<std::uint8_t>((3737 * in[0] + 19234 * in[1] + 9797 * in[2]) >> 15);
  }
  return grey;
}

Expected<cv::Mat> ReadFrameBgr(const fs::path& camera_dir, const std::string& file,
                               const HeldImages* held) {
  if (const ImageRgb8* image = held ? held->Find(file) : nullptr) {
    const cv::Mat rgb(image->height, image->width, CV_8UC3,
                      const_cast<std::uint8_t*>(image->data.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
  }
  const fs::path path = camera_dir / file;
  cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) return Status::Error(path.string() + ": cannot read image");
  return bgr;
}

Expected<VoResult> RunVisualOdometry(const fs::path& dataset, const VoOptions& options,
                                     const FrameProgressFn& progress, const FrameImageFn& on_image,
                                     const HeldImages* held) {
  Expected<CameraModel> camera = ReadCalib(dataset / "camera" / "calib.yaml");
  if (!camera.ok()) return camera.status();
  Expected<std::vector<FrameRecord>> frames = ReadFrames(dataset / "camera" / "frames.csv");
  if (!frames.ok()) return frames.status();
  if (frames->size() < 2)
    return Status::Error((dataset / "camera" / "frames.csv").string() + ": fewer than two frames");
  VisualOdometry vo(*camera, options);
  for (size_t i = 0; i < frames->size(); ++i) {
    const FrameRecord& f = (*frames)[i];
    const Expected<cv::Mat> read = ReadFrameBgr(dataset / "camera", f.file, held);
    if (!read.ok()) return read.status();
    const cv::Mat& bgr = *read;
    if (bgr.cols != camera->width || bgr.rows != camera->height) {
      const fs::path image = dataset / "camera" / f.file;
      return Status::Error(image.string() + ": image is " + std::to_string(bgr.cols) + "x" +
                           std::to_string(bgr.rows) + ", calib.yaml says " +
                           std::to_string(camera->width) + "x" + std::to_string(camera->height));
    }
    const cv::Mat off_surface = on_image ? on_image(i, bgr) : cv::Mat();
    vo.AddFrame(f.index, f.t_s, GreyOfBgr(bgr), off_surface);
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
