// The deck's surface keys: each changes the texture the way it says.
#include "sim/world/deck_texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace trisense::sim {
namespace {

// Grey levels along a line from (x0, y0) in steps of (dx, dy).
std::vector<float> Line(const DeckTexture& t, float x0, float y0, float dx, float dy, int n) {
  std::vector<float> g;
  for (int i = 0; i < n; ++i) g.push_back(t.GreyLevel(x0 + i * dx, y0 + i * dy));
  return g;
}

// The fine texture's strength: rms difference of neighbouring 1 mm samples.
double FineVariation(const DeckTexture& t) {
  const std::vector<float> g = Line(t, 1.0f, 0.3f, 0.001f, 0.0007f, 4000);
  double sum = 0.0;
  for (size_t i = 1; i < g.size(); ++i) sum += std::pow(g[i] - g[i - 1], 2);
  return std::sqrt(sum / (g.size() - 1));
}

TEST(DeckTexture, ContrastAndSmoothFinishScaleTheFineTexture) {
  DeckConfig deck;
  const double broom = FineVariation(DeckTexture(deck, 5));
  deck.texture_contrast = 2.0;
  const double doubled = FineVariation(DeckTexture(deck, 5));
  deck.texture_contrast = 1.0;
  deck.finish = "smooth";
  const double smooth = FineVariation(DeckTexture(deck, 5));
  // Through the sRGB curve the ratio is near, not exactly, the octaves' gain.
  EXPECT_NEAR(doubled / broom, 2.0, 0.3);
  // A trowelled finish: a fainter matrix and fewer grains.
  EXPECT_LT(smooth, 0.75 * broom);
  EXPECT_GT(smooth, 0.2 * broom);
}

// Real pavement is a grey matrix with sparse bright chips and dark pores:
// its grey levels have heavy tails (positive excess kurtosis) and a few
// percent of the points lie far from the matrix on either side.
TEST(DeckTexture, BroomIsAMatrixWithSparseBrightAndDarkGrains) {
  DeckConfig deck;
  deck.texture.stain_contrast = 0.0;  // the matrix and grains alone
  const DeckTexture texture(deck, 21);
  std::vector<double> g;
  for (int i = 0; i < 400; ++i) {
    for (int j = 0; j < 400; ++j) g.push_back(texture.GreyLevel(2.0f + 0.0013f * i, 0.0017f * j));
  }
  double mean = 0.0;
  for (double v : g) mean += v;
  mean /= g.size();
  double m2 = 0.0, m4 = 0.0;
  int bright = 0, dark = 0;
  for (double v : g) {
    m2 += (v - mean) * (v - mean);
    m4 += std::pow(v - mean, 4);
  }
  m2 /= g.size();
  m4 /= g.size();
  const double sd = std::sqrt(m2);
  for (double v : g) {
    bright += v > mean + 3.0 * sd;
    dark += v < mean - 3.0 * sd;
  }
  EXPECT_GT(m4 / (m2 * m2) - 3.0, 1.0) << "excess kurtosis";
  EXPECT_GT(bright, 0.002 * g.size());
  EXPECT_GT(dark, 0.002 * g.size());
  EXPECT_LT(bright + dark, 0.1 * g.size());
}

// Tined: transverse grooves (along y) whose spacing along x lies in the
// 9.5-28.5 mm of the groove cells, about 53 per metre; a line along y meets none
// or stays in one.
TEST(DeckTexture, TinedGroovesRunAcrossTheDeckAtTheirSpacing) {
  DeckConfig deck;
  const DeckTexture broom(deck, 9);
  deck.finish = "tined";
  const DeckTexture tined(deck, 9);
  const float step = 0.00025f;
  const int n = 4000;  // one metre along x
  const std::vector<float> a = Line(broom, 2.0f, 0.2f, step, 0.0f, n);
  const std::vector<float> b = Line(tined, 2.0f, 0.2f, step, 0.0f, n);
  std::vector<double> centres;
  int start = -1;
  for (int i = 0; i < n; ++i) {
    const bool in = b[i] < 0.8f * a[i];
    if (in && start < 0) start = i;
    if (!in && start >= 0) {
      centres.push_back(0.5 * (start + i - 1) * step);
      start = -1;
    }
  }
  EXPECT_NEAR(static_cast<double>(centres.size()), 1.0 / 0.019, 6.0);
  for (size_t i = 1; i < centres.size(); ++i) {
    EXPECT_GT(centres[i] - centres[i - 1], 0.0090) << i;
    EXPECT_LT(centres[i] - centres[i - 1], 0.0290) << i;
  }
  // Along y at a groove's centre: the groove all the way (0.5 m).
  const float x = 2.0f + static_cast<float>(centres[3]);
  const std::vector<float> along_a = Line(broom, x, -0.25f, 0.0f, 0.001f, 500);
  const std::vector<float> along_b = Line(tined, x, -0.25f, 0.0f, 0.001f, 500);
  for (size_t i = 0; i < along_a.size(); ++i) ASSERT_LT(along_b[i], 0.8f * along_a[i]) << i;
}

// Wet spots cover the asked share of the deck and darken it; repair patches
// change a few per cent of it.
TEST(DeckTexture, WetSpotsAndPatchesCoverTheirShare) {
  DeckConfig deck;
  const DeckTexture dry(deck, 3);
  deck.texture.wet_fraction = 0.3;
  const DeckTexture wet(deck, 3);
  deck.texture.wet_fraction = 0.0;
  deck.texture.patch_count = 3;
  const DeckTexture patched(deck, 3);
  int wet_points = 0, changed = 0, n = 0;
  double darkening = 0.0;
  for (float x = 0.02f; x < deck.length_m; x += 0.05f) {
    for (float y = -0.5f * static_cast<float>(deck.width_m) + 0.02f; y < 0.5f * deck.width_m;
         y += 0.05f, ++n) {
      const float d = dry.GreyLevel(x, y);
      if (wet.WetShare(x, y) > 0.99f) {
        ++wet_points;
        darkening += wet.GreyLevel(x, y) / d;
      }
      changed += patched.GreyLevel(x, y) != d;
    }
  }
  EXPECT_NEAR(static_cast<double>(wet_points) / n, 0.3, 0.04);
  EXPECT_NEAR(darkening / wet_points, 0.55, 0.01);
  // Three patches of 0.3-1.2 m sides on a 36 m^2 deck: 0.75 % to 12 %.
  EXPECT_GT(changed, n * 0.0075);
  EXPECT_LT(changed, n * 0.12);
}

// A batch finds the joints, patches and cracks near each of its stretches
// (DeckTexture::Details): a long row gives every point what the point alone
// gets, and the features do reach the rows.
TEST(DeckTexture, ARowGetsTheDetailsItsPointsGetAlone) {
  DeckConfig deck;
  deck.length_m = 12.0;
  deck.texture.crack_count = 60;
  deck.texture.patch_count = 6;
  deck.texture.joint_spacing_m = 1.5;
  const DeckTexture detailed(deck, 9);
  deck.texture.crack_count = 0;
  deck.texture.patch_count = 0;
  deck.texture.joint_spacing_m = 0.0;
  const DeckTexture plain(deck, 9);
  constexpr int kRow = 2560;
  std::vector<float> x(kRow), y(kRow), grey(kRow);
  int marked = 0;
  for (float y0 = -1.7f; y0 < 1.7f; y0 += 0.013f) {
    // A row across the deck ends, slanted like a row of an image.
    for (int i = 0; i < kRow; ++i) {
      x[i] = -0.3f + 0.005f * static_cast<float>(i);
      y[i] = y0 + 0.0004f * static_cast<float>(i);
    }
    detailed.GreyLevels(x.data(), y.data(), kRow, 1, grey.data());
    for (int i = 0; i < kRow; ++i) {
      ASSERT_EQ(grey[i], detailed.GreyLevel(x[i], y[i])) << x[i] << ", " << y[i];
      marked += grey[i] != plain.GreyLevel(x[i], y[i]);
    }
  }
  EXPECT_GT(marked, 2000) << "joints, patches and cracks on the rows";
}

// A row skips the wet noise where its bound keeps a chunk of pixels below
// the spots' threshold (DeckTexture::Finish): every pixel is darkened by
// exactly what its own wet share gives, in the spots, at their borders and
// away from them.
TEST(DeckTexture, ARowDarkensEachPixelByItsOwnWetShare) {
  DeckConfig deck;
  deck.length_m = 12.0;
  deck.texture.crack_count = 0;
  deck.texture.wet_fraction = 0.3;
  const DeckTexture wet(deck, 4);
  deck.texture.wet_fraction = 0.0;
  const DeckTexture dry(deck, 4);
  constexpr int kGroup = 4, kRow = 2560;
  std::vector<float> x(kRow), y(kRow), grey_wet(kRow), grey_dry(kRow);
  int in_spots = 0, at_borders = 0;
  for (float y0 = -1.7f; y0 < 1.7f; y0 += 0.021f) {
    // Pixels of four samples a millimetre apart, 2 mm from pixel to pixel.
    for (int i = 0; i < kRow; ++i) {
      const auto pixel = static_cast<float>(i / kGroup), sample = static_cast<float>(i % kGroup);
      x[i] = 0.5f + 0.0021f * pixel + 0.001f * sample;
      y[i] = y0 + 0.0003f * pixel + 0.001f * static_cast<float>(i % 2);
    }
    wet.GreyLevels(x.data(), y.data(), kRow, kGroup, grey_wet.data());
    dry.GreyLevels(x.data(), y.data(), kRow, kGroup, grey_dry.data());
    for (int i = 0; i < kRow; ++i) {
      const int first = i / kGroup * kGroup;
      const float share = wet.WetShare(x[first], y[first]);
      ASSERT_EQ(grey_wet[i], grey_dry[i] * (1.0f - 0.45f * share)) << x[i] << ", " << y[i];
      in_spots += share == 1.0f;
      at_borders += share > 0.0f && share < 1.0f;
    }
  }
  EXPECT_GT(in_spots, 10000) << "the rows cross wet spots";
  EXPECT_GT(at_borders, 100) << "and their borders";
}

}  // namespace
}  // namespace trisense::sim
