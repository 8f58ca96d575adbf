#include "core/io/option_keys.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace trisense::core {
namespace {

struct Inner {
  double ratio = 0.5;
  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"ratio", "", "a share", 0.0, 1.0}, o.ratio);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct Outer {
  int count = 3;
  bool on = true;
  Inner inner;
  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"count", "", "how many", 1, 10}, o.count);
    v({"on", "", "a switch"}, o.on);
    v.Group("inner", o.inner);
  }
};

TEST(CheckOptions, EveryRangeAndTheNestedStructsByName) {
  Outer o;
  EXPECT_TRUE(CheckOptions(o).ok());
  o.count = 11;
  EXPECT_EQ(CheckOptions(o).message(), "count: must be in [1, 10] (got 11)");
  o.count = 1;  // a closed range
  o.inner.ratio = -0.1;
  EXPECT_EQ(CheckOptions(o).message(), "inner.ratio: must be in [0, 1] (got -0.1)");
  o.inner.ratio = std::nan("");
  EXPECT_FALSE(CheckOptions(o).ok());
}

TEST(DidYouMean, TheSameNameInAnotherSectionFirst) {
  const std::vector<std::string> known = {"camera.fps", "camera.hfov_deg", "gpr.fps_max",
                                          "optimize.beta_max"};
  EXPECT_EQ(DidYouMean("fps", known), " (did you mean 'camera.fps'?)");
  EXPECT_EQ(DidYouMean("beta_max", known), " (did you mean 'optimize.beta_max'?)");
  EXPECT_EQ(DidYouMean("gpr.beta_max", known), " (did you mean 'optimize.beta_max'?)");
}

TEST(DidYouMean, ElseTheNearestTypoWithinThreeEdits) {
  const std::vector<std::string> known = {"camera.fps", "camera.hfov_deg", "deck.width_m"};
  EXPECT_EQ(DidYouMean("camera.fsp", known), " (did you mean 'camera.fps'?)");
  EXPECT_EQ(DidYouMean("deck.widht_m", known), " (did you mean 'deck.width_m'?)");
  EXPECT_EQ(DidYouMean("camera.frames_per_second", known), "");
  EXPECT_EQ(DidYouMean("x", {}), "");
}

}  // namespace
}  // namespace trisense::core
