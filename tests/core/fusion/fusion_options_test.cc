// `fuse --config`: a YAML map of fusion keys, each optional, unknown ones refused.
#include "core/fusion/fusion_options.h"

#include <gtest/gtest.h>

#include "core/io/file_util.h"
#include "tests/test_util.h"

namespace trisense::core {
namespace {

std::filesystem::path Config(const std::string& name, const std::string& text) {
  const std::filesystem::path p = testing::TempDir("fusion_options") / (name + ".yaml");
  EXPECT_TRUE(WriteTextFile(p, text).ok());
  return p;
}

TEST(FusionOptions, KeysSetTheirFieldsAndTheRestKeepDefaults) {
  const FusionOptions o =
      ReadFusionOptions(Config("set", "use_plate_size: true\nvo_import: /data/orb\n")).value();
  EXPECT_TRUE(o.use_plate_size);
  EXPECT_EQ(o.vo_import, "/data/orb");
  EXPECT_EQ(o.max_resync_rounds, FusionOptions().max_resync_rounds);
  const FusionOptions empty = ReadFusionOptions(Config("empty", "")).value();
  EXPECT_FALSE(empty.use_plate_size);
  EXPECT_TRUE(empty.vo_import.empty());
}

TEST(FusionOptions, BadConfigsNameTheFileLineAndKey) {
  const auto error = [](const std::string& name, const std::string& text) {
    const Expected<FusionOptions> o = ReadFusionOptions(Config(name, text));
    EXPECT_FALSE(o.ok()) << text;
    return o.ok() ? std::string() : o.status().message();
  };
  EXPECT_NE(error("unknown", "use_plate_size: true\nuse_plate_sise: true\n")
                .find("unknown.yaml:2: use_plate_sise: unknown key"),
            std::string::npos);
  EXPECT_NE(error("type", "use_plate_size: sometimes\n").find("expected true or false"),
            std::string::npos);
  EXPECT_NE(error("list", "- 1\n").find("expected a map"), std::string::npos);
  EXPECT_NE(error("syntax", "use_plate_size: [\n").find("YAML syntax"), std::string::npos);
  EXPECT_NE(error("key", "? [a]\n: 1\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error("folder", "vo_import: [a, b]\n").find("expected a folder"), std::string::npos);
  EXPECT_FALSE(ReadFusionOptions("/nonexistent/fusion.yaml").ok());
}

}  // namespace
}  // namespace trisense::core
