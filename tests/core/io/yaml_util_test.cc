// Dotted keys written as nested YAML (the resolved scenario and fusion
// configuration) read back to the same keys and values.
#include "core/io/yaml_util.h"

#include <gtest/gtest.h>

namespace trisense::core {
namespace {

TEST(NestedYamlWriter, SectionsOpenAndCloseWithTheKeys) {
  NestedYamlWriter yaml("# header\n");
  yaml.Add("vo.extractor.features", "1000");
  yaml.Add("vo.extractor.levels", "8");
  yaml.Add("vo.min_tracked", "25");
  yaml.Add("use_plate_size", "false");
  yaml.AddTopLevel("plates: []\n");
  yaml.Add("optimize.beta_max", "1e+08");
  EXPECT_EQ(yaml.text(),
            "# header\nvo:\n  extractor:\n    features: 1000\n    levels: 8\n  min_tracked: 25\n"
            "use_plate_size: false\nplates: []\noptimize:\n  beta_max: 1e+08\n");
  const YAML::Node back = YAML::Load(yaml.text());
  EXPECT_EQ(back["vo"]["extractor"]["levels"].as<int>(), 8);
  EXPECT_EQ(back["optimize"]["beta_max"].as<double>(), 1e8);
  EXPECT_EQ(SplitDottedKey("a.b.c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(SplitDottedKey("seed"), (std::vector<std::string>{"seed"}));
}

}  // namespace
}  // namespace trisense::core
