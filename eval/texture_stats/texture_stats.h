#pragma once
// How a deck image's texture compares with road-surface photographs: the
// statistics of DESIGN.md section 8 and of docs/simulator.md "Texture",
// measured the way the photographs were. Grey is the luminance (OpenCV's
// BGR2GRAY on 8 bits); RMS contrast is std / mean; a band's contrast is the
// std of a difference of Gaussians (sigma a to b px) over the mean, a border
// of 3 b px left out; corners are FAST at threshold 20 with non-maximum
// suppression, per 10^4 px; kurtosis is the grey levels' excess kurtosis.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/io/status.h"
#include "sim/scenario/scenario.h"

namespace trisense::eval {

struct TextureStats {
  double rms_contrast = 0.0;
  double dog_1_2 = 0.0;  // band contrast, sigma 1-2 px
  double dog_2_4 = 0.0;
  double dog_4_8 = 0.0;
  double fast_per_10k_px = 0.0;
  double excess_kurtosis = 0.0;
};

// The statistics of one image (8-bit BGR or grey).
TextureStats MeasureTexture(const cv::Mat& image);

// Each column's median over images.
TextureStats MedianTexture(const std::vector<TextureStats>& per_image);

// Up to `frames` frames of the scenario's survey with no plate in view,
// spread evenly over it, rendered as the survey's camera takes them (its
// exposure, gain, vignetting and noise; without the cart's shadow, which is
// the lighting's and which photographs of a pavement do not have), and their median
// statistics. An error if the survey has no plate-free frame.
core::Expected<TextureStats> SurveyTexture(const sim::Scenario& scenario, int frames, int threads,
                                           int* measured = nullptr);

// A Markdown table row: | label | rms | dog... | fast | kurtosis |.
std::string TextureRow(const std::string& label, const TextureStats& s);

}  // namespace trisense::eval
