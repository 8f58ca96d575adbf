#include "sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace trisense::sim {
namespace {

const std::string kPlates =
    "landmarks:\n  - {x_m: 2.0, y_m: 0.0, yaw_deg: 0.0, length_m: 0.3, width_m: 0.6}\n";

std::string ErrorOf(const std::string& text, const std::vector<Override>& overrides = {}) {
  core::Expected<Scenario> s = LoadScenarioText(text, "test.yaml", overrides);
  EXPECT_FALSE(s.ok()) << "expected an error for:\n" << text;
  return s.ok() ? "" : s.status().message();
}

std::string ReadSource(const std::string& relative) {
  std::ifstream in(std::string(TRISENSE_SOURCE_DIR) + "/" + relative);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Scenario, MinimalScenarioTakesTheDefaults) {
  core::Expected<Scenario> s = LoadScenarioText(kPlates, "test.yaml", {});
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->camera.width_px, Scenario().camera.width_px);
  EXPECT_EQ(s->landmarks.size(), 1u);
  EXPECT_DOUBLE_EQ(s->landmarks[0].thickness_m, LandmarkConfig().thickness_m);
}

// scenarios/ideal.yaml is the field-like default's survey with every
// nuisance key off, and the shipped scenarios are field-like.
TEST(Scenario, IdealIsTheDefaultSurveyWithoutTheNuisance) {
  const std::string dir = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/";
  Scenario field = LoadScenario(dir + "paper_bridge.yaml", {}).value();
  Scenario ideal = LoadScenario(dir + "ideal.yaml", {}).value();
  EXPECT_GT(field.rig.calib_error_m, 0.0);
  EXPECT_GT(field.camera.exposure_s, 0.0);
  EXPECT_GT(field.gpr.clutter, 0.0);
  field.gates.clear();  // each is gated on its own studies
  ideal.gates.clear();
  const auto body = [](const std::string& text) { return text.substr(text.find('\n')); };
  EXPECT_EQ(body(FormatScenario(Idealised(field))), body(FormatScenario(ideal)));
  EXPECT_NE(FormatScenario(field), FormatScenario(ideal));
  for (const char* name : {"straight_line", "long_deck"}) {
    const Scenario s = LoadScenario(dir + name + ".yaml", {}).value();
    EXPECT_EQ(s.camera.calib_error_px, field.camera.calib_error_px) << name;
    EXPECT_EQ(s.plate_finish.wear, field.plate_finish.wear) << name;
    EXPECT_EQ(s.gpr.ringing, field.gpr.ringing) << name;
  }
}

TEST(Scenario, UnknownKeyNamesFileLineAndSuggests) {
  const std::string msg = ErrorOf(kPlates + "camera:\n  fsp: 10\n");
  EXPECT_NE(msg.find("test.yaml:4: camera.fsp: unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("camera.fps"), std::string::npos) << msg;
}

TEST(Scenario, UnknownSectionAndPlateKeyAreErrors) {
  EXPECT_NE(ErrorOf(kPlates + "lidar:\n  rate: 10\n").find("lidar: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("landmarks:\n  - {x_m: 2.0, y_m: 0, yaw_deg: 0, length_m: 0.3, width_m: 0.6, "
                    "colour: red}\n")
                .find("landmarks.0.colour: unknown key"),
            std::string::npos);
}

TEST(Scenario, WrongTypeIsNamed) {
  const std::string msg = ErrorOf(kPlates + "camera:\n  fps: fast\n");
  EXPECT_NE(msg.find("test.yaml:4: camera.fps: expected a number (got 'fast')"), std::string::npos)
      << msg;
  EXPECT_NE(ErrorOf(kPlates + "trajectory:\n  passes: 2.5\n").find("expected an integer"),
            std::string::npos);
}

// sim carries the fusion: block as given (the core checks its keys: see
// tests/core/fusion/fusion_options_test.cc); --set fusion.KEY comes after the
// file's keys, and the block reads back.
TEST(Scenario, FusionKeysAreCarriedWithWhereTheyWereSet) {
  const Scenario s = LoadScenarioText(kPlates +
                                          "fusion:\n  use_plate_size: true\n"
                                          "  optimize:\n    beta_max: 1e7\n",
                                      "test.yaml", {{"fusion.optimize.alpha0", "50"}})
                         .value();
  ASSERT_EQ(s.fusion.settings.size(), 3u);
  EXPECT_EQ(s.fusion.settings[0].key, "use_plate_size");
  EXPECT_EQ(s.fusion.settings[0].value, "true");
  EXPECT_EQ(s.fusion.settings[0].where, "test.yaml:4: fusion.use_plate_size");
  EXPECT_EQ(s.fusion.settings[1].key, "optimize.beta_max");
  EXPECT_EQ(s.fusion.settings[1].value, "1e7");
  EXPECT_EQ(s.fusion.settings[2].key, "optimize.alpha0");
  EXPECT_EQ(s.fusion.settings[2].where, "--set fusion.optimize.alpha0=50: fusion.optimize.alpha0");
  const std::string text = FormatScenario(s);
  const Scenario back = LoadScenarioText(text, "back.yaml", {}).value();
  ASSERT_EQ(back.fusion.settings.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.fusion.settings[i].key, s.fusion.settings[i].key);
    EXPECT_EQ(back.fusion.settings[i].value, s.fusion.settings[i].value);
  }
  EXPECT_EQ(FormatScenario(back), text);
  EXPECT_NE(ErrorOf(kPlates + "fusion:\n  optimize: [1, 2]\n").find("expected a single value"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "fusion: 3\n").find("expected a map of fusion keys"),
            std::string::npos);
}

TEST(Scenario, NonPositiveFpsIsOutOfRange) {
  const std::string msg = ErrorOf(kPlates + "camera:\n  fps: 0\n");
  EXPECT_NE(msg.find("camera.fps: must be in (0, 1000] (got 0)"), std::string::npos) << msg;
  EXPECT_NE(ErrorOf(kPlates + "camera:\n  fps: -5\n").find("camera.fps"), std::string::npos);
}

TEST(Scenario, CameraBelowTheDeckIsRejected) {
  EXPECT_NE(ErrorOf(kPlates + "camera:\n  height_m: -0.5\n").find("camera.height_m: must be"),
            std::string::npos);
  // Above zero but not above the plates is no better.
  EXPECT_NE(ErrorOf(kPlates + "camera:\n  height_m: 0.01\n").find("camera must be above the deck"),
            std::string::npos);
}

TEST(Scenario, PlateOffTheDeckIsRejected) {
  const std::string msg = ErrorOf(
      "deck:\n  length_m: 5\nlandmarks:\n  - {x_m: 4.9, y_m: 0.0, yaw_deg: 0, length_m: 0.6, "
      "width_m: 0.3}\n");
  EXPECT_NE(msg.find("test.yaml:4: landmarks.0: plate lies off the deck"), std::string::npos)
      << msg;
}

TEST(Scenario, OverlappingPlatesAreRejected) {
  EXPECT_NE(ErrorOf("landmarks:\n  - {x_m: 2.0, y_m: 0, yaw_deg: 0, length_m: 0.3, width_m: 0.6}\n"
                    "  - {x_m: 2.2, y_m: 0, yaw_deg: 0, length_m: 0.3, width_m: 0.6}\n")
                .find("overlaps"),
            std::string::npos);
}

TEST(Scenario, MissingPlatesAreAnError) {
  EXPECT_NE(ErrorOf("camera:\n  fps: 5\n").find("landmarks: missing"), std::string::npos);
}

TEST(Scenario, SetOverridesWithTheSameChecks) {
  core::Expected<Scenario> s =
      LoadScenarioText(kPlates, "test.yaml", {{"encoder.scale_error", "0.015"}});
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->encoder.scale_error, 0.015);
  EXPECT_NE(
      ErrorOf(kPlates, {{"camera.fps", "-1"}}).find("--set camera.fps=-1: camera.fps: must be"),
      std::string::npos);
  EXPECT_NE(ErrorOf(kPlates, {{"camera.fsp", "5"}}).find("--set camera.fsp=5: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates, {{"camera.fps", "[1, 2]"}}).find("expected a single value"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates, {{"landmarks.0.x_m", "99"}}).find("--set landmarks.0.x_m=99"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates, {{"landmarks.3.x_m", "1"}}).find("no plate 3"), std::string::npos);
}

TEST(Scenario, ParseOverrideNeedsKeyAndValue) {
  EXPECT_FALSE(ParseOverride("camera.fps").ok());
  EXPECT_FALSE(ParseOverride("=5").ok());
  core::Expected<Override> o = ParseOverride("gpr.samples=512");
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o->key, "gpr.samples");
  EXPECT_EQ(o->value, "512");
}

TEST(Scenario, ResolvedScenarioReadsBackIdentically) {
  core::Expected<Scenario> s =
      LoadScenario("", {{"encoder.scale_error", "0.0123"}, {"seed", "77"}});
  ASSERT_TRUE(s.ok()) << s.status().message();
  const std::string text = FormatScenario(*s);
  core::Expected<Scenario> back = LoadScenarioText(text, "resolved.yaml", {});
  ASSERT_TRUE(back.ok()) << back.status().message() << "\n" << text;
  back->name = s->name;
  EXPECT_EQ(FormatScenario(*back), text);
  EXPECT_EQ(back->seed, 77u);
  EXPECT_DOUBLE_EQ(back->encoder.scale_error, 0.0123);
}

// The keys every plate shares sit beside the list of plates, written whole
// (`landmarks.wear: 0.4`), from a file or --set; a choice key names its
// choices when given another.
TEST(Scenario, PlateWideKeysAndChoices) {
  core::Expected<Scenario> s =
      LoadScenarioText(kPlates + "landmarks.wear: 0.4\ndeck:\n  finish: tined\n", "test.yaml",
                       {{"landmarks.glare", "0.5"}});
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_DOUBLE_EQ(s->plate_finish.wear, 0.4);
  EXPECT_DOUBLE_EQ(s->plate_finish.glare, 0.5);
  EXPECT_EQ(s->deck.finish, "tined");
  const std::string text = FormatScenario(*s);
  EXPECT_NE(text.find("\nlandmarks.wear: 0.4\n"), std::string::npos) << text;
  core::Expected<Scenario> back = LoadScenarioText(text, "resolved.yaml", {});
  ASSERT_TRUE(back.ok()) << back.status().message() << "\n" << text;
  EXPECT_DOUBLE_EQ(back->plate_finish.glare, 0.5);
  EXPECT_EQ(back->deck.finish, "tined");
  EXPECT_NE(ErrorOf(kPlates + "deck:\n  finish: brushed\n")
                .find("test.yaml:4: deck.finish: expected one of broom, tined, smooth (got "
                      "'brushed')"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "landmarks.wear: 1.5\n").find("landmarks.wear: must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "camera.fps: 4\ncamera:\n  fps: 5\n").find("set twice"),
            std::string::npos);
}

TEST(Scenario, GatesAreBoundsThatReadBack) {
  const Scenario s =
      LoadScenarioText(kPlates +
                           "gates:\n  e_tri_pct.p95: {max: 0.9}\n"
                           "  success_rate: {min: 0.99}\n  x.mean: {min: 1, max: 2}\n",
                       "test.yaml", {})
          .value();
  ASSERT_EQ(s.gates.size(), 3u);
  EXPECT_EQ(s.gates[0].metric, "e_tri_pct.p95");
  EXPECT_DOUBLE_EQ(*s.gates[0].max, 0.9);
  EXPECT_FALSE(s.gates[0].min);
  EXPECT_DOUBLE_EQ(*s.gates[1].min, 0.99);
  const std::string text = FormatScenario(s);
  EXPECT_EQ(FormatScenario(LoadScenarioText(text, "back.yaml", {}).value()), text);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  e_tri_pct.p95: {maximum: 0.9}\n")
                .find("test.yaml:4: gates.e_tri_pct.p95.maximum"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  e_tri_pct.p95: {max: low}\n").find("expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  e_tri_pct.p95: 0.9\n").find("expected {max"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates: [1]\n").find("gates"), std::string::npos);
}

// Found by tests/fuzz/scenario_fuzz.cc: a key that is not a name (null, a
// list) threw from yaml-cpp instead of giving an error.
TEST(Scenario, KeysThatAreNotNamesAreErrors) {
  EXPECT_NE(ErrorOf(ReadSource("tests/fuzz/corpus/scenario/crash_null_key.yaml"))
                .find("expected a key name"),
            std::string::npos);
  EXPECT_NE(ErrorOf("? [1, 2]\n: 3\n" + kPlates).find("expected a key name"), std::string::npos);
  EXPECT_NE(
      ErrorOf("landmarks:\n  - {x_m: 1, ? [a]: 2}\n").find("landmarks.0: expected a key name"),
      std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  ? [a]\n  : {max: 1}\n").find("gates"), std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  e_tri_pct.p95: {? [a]: 1}\n").find("unknown key"),
            std::string::npos);
}

// Found by tests/fuzz/scenario_fuzz.cc: a fusion key with a NUL in its name
// was carried, and written back as a line that loaded as another key.
TEST(Scenario, FusionKeysAreNames) {
  EXPECT_NE(ErrorOf(kPlates + "fusion:\n  optimize:\n    \"beta\\0max\": 1\n")
                .find("test.yaml:5: fusion.optimize: a fusion key is a name"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "fusion:\n  'a b': 1\n").find("a fusion key is a name"),
            std::string::npos);
}

// Found by tests/fuzz/scenario_fuzz.cc: a gate named with a control
// character loaded, and was written back as a line the loader then refused.
TEST(Scenario, GateNamesAreMetricStatNames) {
  EXPECT_NE(ErrorOf(ReadSource("tests/fuzz/corpus/scenario/crash_gate_key_newline.yaml"))
                .find("a gate is named metric.stat"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  \"e_tri_pct.p95\\n\": {max: 1}\n").find("gates"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "gates:\n  \"a b\": {max: 1}\n").find("a gate is named"),
            std::string::npos);
}

TEST(Scenario, SeedsAreBelow2To63) {
  EXPECT_EQ(ParseSeed("9223372036854775807", "--seed").value(), 9223372036854775807ULL);
  EXPECT_EQ(ParseSeed("0", "--seed").value(), 0u);
  for (const char* bad :
       {"-1", "9223372036854775808", "18446744073709551615", "1e3", "", " 1", "0x1"}) {
    const auto r = ParseSeed(bad, "--seed");
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.status().message().find("--seed"), std::string::npos);
  }
  EXPECT_NE(ErrorOf(kPlates + "seed: 9223372036854775808\n").find("[0, 2^63)"), std::string::npos);
  EXPECT_NE(ErrorOf(kPlates + "seed: -1\n").find("seed"), std::string::npos);
}

TEST(Scenario, BuiltinDefaultIsPaperBridge) {
  core::Expected<Scenario> builtin = LoadScenario("", {});
  core::Expected<Scenario> file =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/paper_bridge.yaml", {});
  ASSERT_TRUE(builtin.ok() && file.ok());
  EXPECT_EQ(builtin->name, "paper_bridge");
  EXPECT_EQ(FormatScenario(*builtin), FormatScenario(*file));
}

TEST(Scenario, ShippedScenariosHaveTheirShape) {
  const std::string dir = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/";
  core::Expected<Scenario> paper = LoadScenario(dir + "paper_bridge.yaml", {});
  ASSERT_TRUE(paper.ok()) << paper.status().message();
  EXPECT_EQ(paper->landmarks.size(), 2u);
  EXPECT_EQ(paper->trajectory.passes, 3);
  EXPECT_GE(paper->camera.height_m, 1.0);
  EXPECT_DOUBLE_EQ(paper->gpr.center_freq_ghz, 1.6);
  EXPECT_EQ(paper->gpr.samples, 1024);
  EXPECT_DOUBLE_EQ(paper->gpr.range_ns, 8.0);
  EXPECT_DOUBLE_EQ(paper->gpr.scans_per_m, 390.0);
  EXPECT_DOUBLE_EQ(paper->encoder.pulses_per_m, 1785.0);
  EXPECT_GT(std::hypot(paper->rig.gpr_offset_x_m, paper->rig.gpr_offset_y_m), 0.0);
  core::Expected<Scenario> line = LoadScenario(dir + "straight_line.yaml", {});
  ASSERT_TRUE(line.ok()) << line.status().message();
  EXPECT_EQ(line->trajectory.passes, 1);
  EXPECT_EQ(line->landmarks.size(), 2u);
  core::Expected<Scenario> longd = LoadScenario(dir + "long_deck.yaml", {});
  ASSERT_TRUE(longd.ok()) << longd.status().message();
  EXPECT_GE(longd->deck.length_m, 30.0);
  EXPECT_GE(longd->landmarks.size(), 6u);
  EXPECT_GE(longd->trajectory.passes, 2);
}

TEST(Scenario, ReadmeDocumentsEveryKey) {
  const std::string readme = ReadSource("scenarios/README.md");
  ASSERT_FALSE(readme.empty());
  for (const KeyDoc& doc : ScenarioKeyDocs()) {
    EXPECT_NE(readme.find("`" + doc.key + "`"), std::string::npos)
        << doc.key << " is not in scenarios/README.md";
  }
}

}  // namespace
}  // namespace trisense::sim
