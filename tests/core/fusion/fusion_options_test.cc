// The fusion configuration: every key of every stage, each optional in a
// `fuse --config` file (nested or dotted), unknown keys and out-of-range
// values refused by Check() with one line naming the key, and the resolved
// configuration written as YAML that reads back to the same options.
#include "core/fusion/fusion_options.h"

#include <gtest/gtest.h>

#include <set>
#include <type_traits>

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
  EXPECT_EQ(o.optimize.max_resync_rounds, FusionOptions().optimize.max_resync_rounds);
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
  EXPECT_NE(error("folder", "vo_import: [a, b]\n").find("vo_import: expected a single value"),
            std::string::npos);
  EXPECT_FALSE(ReadFusionOptions("/nonexistent/fusion.yaml").ok());
}

// Sets the n-th numeric key (in Keys() order) just outside its range.
class BreakOne {
 public:
  BreakOne(int n, bool above) : n_(n), above_(above) {}
  template <class T>
  void operator()(const KeySpec& k, T& field) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (seen_++ != n_) return;
      const double off =
          above_ ? k.hi + std::max(1.0, std::abs(k.hi)) : k.lo - std::max(1.0, std::abs(k.lo));
      field = static_cast<T>(off);
      name_ = prefix_ + k.name;
    }
  }
  template <class S>
  void Group(const char* name, S& sub) {
    const std::string outer = prefix_;
    prefix_ += std::string(name) + ".";
    S::Keys(sub, *this);
    prefix_ = outer;
  }
  int seen() const { return seen_; }
  const std::string& name() const { return name_; }

 private:
  int n_;
  bool above_;
  int seen_ = 0;
  std::string prefix_, name_;
};

TEST(FusionOptions, CheckRefusesEveryOutOfRangeValueNamingTheKey) {
  EXPECT_TRUE(FusionOptions().Check().ok()) << FusionOptions().Check().message();
  int numeric = 0;
  for (int n = 0;; ++n) {
    for (const bool above : {false, true}) {
      FusionOptions o;
      BreakOne breaker(n, above);
      FusionOptions::Keys(o, breaker);
      if (breaker.name().empty()) continue;
      const Status s = o.Check();
      ASSERT_FALSE(s.ok()) << breaker.name();
      EXPECT_EQ(s.message().rfind(breaker.name() + ": must be in [", 0), 0u) << s.message();
      EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
    }
    FusionOptions probe;
    BreakOne counter(n, true);
    FusionOptions::Keys(probe, counter);
    if (counter.name().empty()) break;
    ++numeric;
  }
  EXPECT_GE(numeric, 45);
  // Each stage's struct checks itself, with the key's own name.
  PenalisedFusionOptions eq10;
  eq10.beta_max = 0.0;
  EXPECT_EQ(eq10.Check().message().rfind("beta_max: must be in [", 0), 0u);
  ExtractorOptions extractor;
  extractor.features = 3;
  EXPECT_EQ(extractor.Check().message().rfind("features: must be", 0), 0u);
  GprEventOptions gpr;
  gpr.min_bar_m = -1;
  EXPECT_FALSE(gpr.Check().ok());
  PlateDetectorOptions detector;
  detector.red_chroma_share = 0;
  EXPECT_FALSE(detector.Check().ok());
  CorrespondenceOptions correspondence;
  correspondence.skip_cost = -1;
  EXPECT_FALSE(correspondence.Check().ok());
  VoOptions vo;
  vo.two_view.ratio = 2;
  EXPECT_EQ(vo.Check().message().rfind("two_view.ratio: must be", 0), 0u);
  // A text key's choices and a rule between two keys reach the fusion's
  // Check() through the nested structs' own, prefixed.
  FusionOptions choice;
  choice.optimize.solver = "qr";
  EXPECT_EQ(choice.Check().message(),
            "optimize.solver: must be lm_cg, dogleg_cholesky or lm_cholesky (got qr)");
  FusionOptions rule;
  rule.vo.extractor.min_fast_threshold = rule.vo.extractor.fast_threshold + 1;
  EXPECT_EQ(rule.Check().message().rfind("vo.extractor.min_fast_threshold: must be at most", 0), 0u)
      << rule.Check().message();
}

TEST(FusionOptions, EveryKeyIsDocumentedWithItsDefault) {
  const std::vector<FusionKeyDoc> docs = FusionKeyDocs();
  EXPECT_GE(docs.size(), 50u);
  std::set<std::string> keys;
  for (const FusionKeyDoc& d : docs) {
    EXPECT_TRUE(keys.insert(d.key).second) << "twice: " << d.key;
    EXPECT_FALSE(d.description.empty()) << d.key;
    EXPECT_FALSE(d.default_value.empty()) << d.key;
  }
  for (const char* k : {"optimize.beta_max", "vo.extractor.features", "gpr_events.min_bar_m",
                        "image_edges.red_chroma_share", "correspondence.skip_cost",
                        "optimize.max_resync_rounds", "use_plate_size"})
    EXPECT_TRUE(keys.count(k)) << k;
}

TEST(FusionOptions, NestedAndDottedKeysAndValuesRefusedWithTheirPlace) {
  const FusionOptions o = ReadFusionOptions(Config("nested",
                                                   "optimize:\n  beta_max: 1e7\n"
                                                   "vo.extractor.features: 800\n"
                                                   "gpr_events:\n  min_bar_m: 0.08\n"))
                              .value();
  EXPECT_DOUBLE_EQ(o.optimize.beta_max, 1e7);
  EXPECT_EQ(o.vo.extractor.features, 800);
  EXPECT_DOUBLE_EQ(o.gpr_events.min_bar_m, 0.08);
  const Expected<FusionOptions> bad =
      ReadFusionOptions(Config("range", "optimize:\n  growth: 1\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("range.yaml:2: optimize.growth: must be in ["),
            std::string::npos)
      << bad.status().message();
  const Expected<FusionOptions> unknown = ReadFusionOptions(Config("typo", "beta_max: 1\n"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find(
                "typo.yaml:1: beta_max: unknown key (did you mean 'optimize.beta_max'?)"),
            std::string::npos)
      << unknown.status().message();
  FusionOptions set;
  EXPECT_TRUE(SetFusionKey(&set, "optimize.iterations", "9").ok());
  EXPECT_EQ(set.optimize.iterations, 9);
  EXPECT_EQ(SetFusionKey(&set, "optimize.iterations", "0").message(),
            "optimize.iterations: must be in [1, 1000] (got 0)");
  EXPECT_EQ(SetFusionKey(&set, "optimize.iterations", "many").message(),
            "optimize.iterations: expected an integer (got 'many')");
}

TEST(FusionOptions, TheResolvedConfigurationReadsBackToTheSameOptions) {
  FusionOptions o;
  o.optimize.beta_max = 3.3e7;
  o.optimize.g_tolerance = 1.0 / 3.0;  // not a short decimal
  o.vo.extractor.features = 1234;
  o.use_plate_size = true;
  o.vo_import = "/data/my run: orb";
  const std::string text = FormatFusionOptions(o);
  const std::filesystem::path p = Config("resolved", text);
  const FusionOptions back = ReadFusionOptions(p).value();
  EXPECT_EQ(FormatFusionOptions(back), text);
  EXPECT_EQ(back.optimize.g_tolerance, 1.0 / 3.0);
  EXPECT_EQ(back.vo_import, "/data/my run: orb");
  EXPECT_TRUE(back.use_plate_size);
  // Every key is written.
  for (const FusionKeyDoc& d : FusionKeyDocs()) {
    const std::string leaf = d.key.substr(d.key.rfind('.') + 1);
    EXPECT_NE(text.find(leaf + ": "), std::string::npos) << d.key;
  }
}

}  // namespace
}  // namespace trisense::core
