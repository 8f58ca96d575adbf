// Study summaries, gates and trials.jsonl on hand-made trial records.
#include "eval/study/summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/io/file_util.h"
#include "eval/study/gate.h"
#include "eval/study/trial_log.h"
#include "tests/test_util.h"

namespace trisense::eval {
namespace {

using json = nlohmann::ordered_json;

TrialRecord Ok(int trial, int cell, double e_tri) {
  TrialRecord r;
  r.trial = trial;
  r.cell = cell;
  r.seed = 100 + trial;
  r.status = "ok";
  r.metrics = {{"e_tri_pct", e_tri}, {"e_wheel_pct", 1.5}, {"ate_gpr_m", {{"rmse", 0.01}}}};
  r.wall_s = 2.0;
  r.rss_mb = 100.0;
  return r;
}

TrialRecord Failed(int trial, int cell, const std::string& reason) {
  TrialRecord r = Ok(trial, cell, 0.0);
  r.status = "failed";
  r.reason = reason;
  r.metrics = {{"e_tri_pct", nullptr}, {"e_wheel_pct", 1.5}, {"status", "failed"}};
  return r;
}

TEST(Summary, CountsFailedTrialsAsInfinity) {
  const std::vector<TrialRecord> records = {Ok(0, 0, 0.4), Failed(1, 0, "no plates"), Ok(2, 0, 0.6),
                                            Failed(3, 0, "no plates"), Ok(4, 1, 0.5)};
  const json s = BuildSummary(records, {"a", "b"}, 6);
  EXPECT_EQ(s["trials_planned"], 6);
  EXPECT_EQ(s["trials"], 5);
  EXPECT_EQ(s["failed"], 2);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), 0.6);
  const json& a = s["cells"][0];
  EXPECT_EQ(a["trials"], 4);
  EXPECT_DOUBLE_EQ(a["success_rate"].get<double>(), 0.5);
  EXPECT_EQ(a["failure_reasons"][0]["reason"], "no plates");
  EXPECT_EQ(a["failure_reasons"][0]["count"], 2);
  // Over {0.4, 0.6, inf, inf}: the median lies between 0.6 and inf.
  EXPECT_EQ(a["metrics"]["e_tri_pct"]["median"], "inf");
  EXPECT_DOUBLE_EQ(a["metrics"]["e_tri_pct"]["min"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(a["metrics"]["e_wheel_pct"]["median"].get<double>(), 1.5);
  EXPECT_EQ(a["metrics"]["ate_gpr_m.rmse"]["max"], "inf");  // the failed trials have none
  EXPECT_DOUBLE_EQ(s["cells"][1]["metrics"]["e_tri_pct"]["median"].get<double>(), 0.5);
  const std::string md = SummaryMarkdown(s);
  EXPECT_NE(md.find("2 × no plates"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 1 | 1 | 0.5 |"), std::string::npos) << md;
}

TEST(Gate, FailsATightBoundAndPassesALooseOne) {
  const json s = BuildSummary({Ok(0, 0, 0.4), Ok(1, 0, 0.6)}, {"all"}, 2);
  const std::vector<GateCase> cases =
      EvaluateGate(s, {ParseGateBound("e_tri_pct.p95=0.5", true).value(),
                       ParseGateBound("e_tri_pct.p95=0.7", true).value(),
                       ParseGateBound("success_rate=1", false).value()})
          .value();
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_FALSE(cases[0].passed);
  EXPECT_DOUBLE_EQ(cases[0].measured, 0.59);
  EXPECT_TRUE(cases[1].passed);
  EXPECT_TRUE(cases[2].passed);
  const std::string xml = GateJunitXml(cases);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"measured 0.59, bound e_tri_pct.p95 &lt;= 0.5\""),
            std::string::npos)
      << xml;
  EXPECT_NE(GateMarkdown(cases).find("FAILED (1 of 3 bounds)"), std::string::npos);
  // A failed trial's +inf fails an upper bound on its error.
  const json f = BuildSummary({Ok(0, 0, 0.4), Failed(1, 0, "x")}, {"all"}, 2);
  EXPECT_FALSE(
      EvaluateGate(f, {ParseGateBound("e_tri_pct.max=100", true).value()}).value()[0].passed);
  EXPECT_FALSE(
      EvaluateGate(f, {ParseGateBound("success_rate=0.99", false).value()}).value()[0].passed);
}

TEST(Gate, RefusesBoundsThatNameNoStatistic) {
  const json s = BuildSummary({Ok(0, 0, 0.4)}, {"all"}, 1);
  for (const char* name : {"e_tri_pctx.p95", "e_tri_pct.p96", "e_tri_pct", "success"}) {
    const auto r = EvaluateGate(s, {ParseGateBound(std::string(name) + "=1", true).value()});
    EXPECT_FALSE(r.ok()) << name;
  }
  for (const char* bad : {"e_tri_pct.p95", "e_tri_pct.p95=x", "e_tri_pct.p95=inf", "=3"})
    EXPECT_FALSE(ParseGateBound(bad, true).ok()) << bad;
  const json study = {
      {"gates",
       {{{"metric", "e_tri_pct.p95"}, {"max", 0.9}}, {{"metric", "success_rate"}, {"min", 0.99}}}}};
  const std::vector<GateBound> b = StudyGateBounds(study);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_TRUE(b[0].is_max);
  EXPECT_FALSE(b[1].is_max);
  EXPECT_DOUBLE_EQ(b[1].value, 0.99);
}

TEST(TrialLog, WholeLinesOnlyAndATornTailIsReported) {
  const std::filesystem::path dir = testing::TempDir("trial_log");
  const std::filesystem::path path = dir / "trials.jsonl";
  EXPECT_TRUE(ReadTrialLog(path).value().records.empty());
  ASSERT_TRUE(AppendTrial(path, Ok(0, 0, 0.4)).ok());
  ASSERT_TRUE(AppendTrial(path, Failed(1, 0, "why")).ok());
  TrialLog log = ReadTrialLog(path).value();
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_FALSE(log.torn_tail);
  EXPECT_EQ(log.records[1].reason, "why");
  EXPECT_EQ(log.records[0].ToJson(), Ok(0, 0, 0.4).ToJson());
  const size_t whole = log.whole_bytes;
  {
    std::ofstream out(path, std::ios::app);
    out << "{\"trial\": 2, \"se";  // a write cut short
  }
  log = ReadTrialLog(path).value();
  EXPECT_EQ(log.records.size(), 2u);
  EXPECT_TRUE(log.torn_tail);
  EXPECT_EQ(log.whole_bytes, whole);
  ASSERT_TRUE(core::WriteTextFile(path, "{\"trial\": 0}\n").ok());
  const auto bad = ReadTrialLog(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("trials.jsonl:1"), std::string::npos);
}

}  // namespace
}  // namespace trisense::eval
