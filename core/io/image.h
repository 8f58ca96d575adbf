#pragma once
// An 8-bit RGB image in row-major, interleaved order, and its PNG file form.
// The type keeps OpenCV out of the simulator's interface.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/io/status.h"

namespace trisense::core {

struct ImageRgb8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  // width * height * 3 bytes, R G B

  ImageRgb8() = default;
  ImageRgb8(int w, int h) : width(w), height(h), data(static_cast<size_t>(w) * h * 3, 0) {}
  std::uint8_t* Pixel(int x, int y) { return &data[(static_cast<size_t>(y) * width + x) * 3]; }
  const std::uint8_t* Pixel(int x, int y) const {
    return &data[(static_cast<size_t>(y) * width + x) * 3];
  }
};

// Writes an RGB PNG (through a temporary name, so a partial file never appears).
Status WritePng(const std::filesystem::path& path, const ImageRgb8& image);
// Encodes an RGB image as PNG bytes; deterministic for the same pixels.
std::vector<std::uint8_t> EncodePng(const ImageRgb8& image);
// Encodes an RGB image as a JPEG file's bytes at `quality` (1-100), as a
// camera that compresses its frames writes them.
std::vector<std::uint8_t> EncodeJpeg(const ImageRgb8& image, int quality);
// Decodes an image file's bytes (PNG, JPEG, ...) as RGB.
Expected<ImageRgb8> DecodeImage(const std::vector<std::uint8_t>& bytes);
// Reads a PNG (or any image OpenCV reads) as RGB.
Expected<ImageRgb8> ReadPng(const std::filesystem::path& path);

}  // namespace trisense::core
