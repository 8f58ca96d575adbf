#pragma once
// Camera images held in memory instead of written as PNGs, by the file name
// frames.csv gives them: what a trial that would delete its images anyway
// (a study's, without --keep-images) hands from the simulator to the fusion,
// saving the PNG encoding and decoding (about a fifth of a trial). The
// fusion reads a held image exactly as it would read its PNG (lossless).

#include <mutex>
#include <string>
#include <unordered_map>

#include "core/io/image.h"

namespace trisense::core {

class HeldImages {
 public:
  // Holds `image` as `file` (e.g. "images/000012.png"); safe to call from
  // several threads at once.
  void Hold(const std::string& file, ImageRgb8 image) {
    const std::lock_guard<std::mutex> lock(mutex_);
    images_[file] = std::move(image);
  }
  // The image held as `file`, or null; not while another thread holds one.
  const ImageRgb8* Find(const std::string& file) const {
    const auto it = images_.find(file);
    return it == images_.end() ? nullptr : &it->second;
  }

 private:
  std::mutex mutex_;
  std::unordered_map<std::string, ImageRgb8> images_;
};

}  // namespace trisense::core
