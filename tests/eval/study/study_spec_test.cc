// A study's definition: argument parsing, the seeds of its trials, the cells
// of its grid and the draws of its varied keys.
#include "eval/study/study_spec.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

namespace trisense::eval {
namespace {

const std::string kStraight = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";

TEST(StudySpec, ParsesSweepsVariesAndShards) {
  const Sweep s = ParseSweep("camera.fps=4,10, 30").value();
  EXPECT_EQ(s.key, "camera.fps");
  EXPECT_EQ(s.values, (std::vector<std::string>{"4", "10", "30"}));
  EXPECT_EQ(ParseSweep("landmarks=[{x_m: 1, y_m: 0}],[]").value().values.size(), 2u);
  for (const char* bad : {"camera.fps", "=1,2", "camera.fps=", "camera.fps=1,,2"})
    EXPECT_FALSE(ParseSweep(bad).ok()) << bad;

  const Vary u = ParseVary("encoder.scale_error=uniform(-0.01,0.02)").value();
  EXPECT_EQ(u.kind, Vary::Kind::kUniform);
  EXPECT_DOUBLE_EQ(u.a, -0.01);
  EXPECT_DOUBLE_EQ(u.b, 0.02);
  EXPECT_EQ(ParseVary("camera.fps=choice(5, 10)").value().choices,
            (std::vector<std::string>{"5", "10"}));
  for (const char* bad :
       {"x=uniform(1,1)", "x=uniform(2,1)", "x=normal(0,0)", "x=normal(0)", "x=gamma(1,2)",
        "x=uniform(a,b)", "x=uniform(0,inf)", "x=choice(1,)", "uniform(0,1)", "x=uniform(0,1"})
    EXPECT_FALSE(ParseVary(bad).ok()) << bad;

  const Shard sh = ParseShard("2/5").value();
  EXPECT_EQ(sh.index, 2);
  EXPECT_EQ(sh.count, 5);
  EXPECT_TRUE(sh.Has(7));
  EXPECT_FALSE(sh.Has(8));
  for (const char* bad : {"5/5", "-1/2", "1/0", "1", "a/b", "0.5/2"})
    EXPECT_FALSE(ParseShard(bad).ok()) << bad;
}

TEST(StudySpec, SlurmArrayVariablesMakeTheShard) {
  ::setenv("SLURM_ARRAY_TASK_ID", "11", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "10", 1);
  bool found = false;
  const Shard s = ShardFromSlurmEnvironment(&found).value();
  EXPECT_TRUE(found);
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  ::setenv("SLURM_ARRAY_TASK_ID", "20", 1);  // outside a contiguous array
  EXPECT_FALSE(ShardFromSlurmEnvironment(&found).ok());
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN"})
    ::unsetenv(v);
  EXPECT_EQ(ShardFromSlurmEnvironment(&found).value().count, 1);
  EXPECT_FALSE(found);
}

TEST(StudySpec, TrialSeedsAreDistinctBelow2To63AndSharedByCells) {
  std::set<std::uint64_t> seeds;
  for (int r = 0; r < 1000; ++r) {
    const std::uint64_t s = TrialSeed(7, r);
    EXPECT_LT(s, 1ULL << 63);
    seeds.insert(s);
  }
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_NE(TrialSeed(7, 0), TrialSeed(8, 0));

  StudySpec spec;
  spec.scenario = kStraight;
  spec.trials = 3;
  spec.sweeps = {ParseSweep("camera.fps=4,10").value(),
                 ParseSweep("camera.height_m=1,1.4").value()};
  EXPECT_EQ(spec.Cells(), 4);
  EXPECT_EQ(spec.TotalTrials(), 12);
  EXPECT_EQ(spec.CellLabel(1), "camera.fps=4, camera.height_m=1.4");
  const TrialPlan a = PlanTrial(spec, 1), b = PlanTrial(spec, 3 * 2 + 1);
  EXPECT_EQ(a.replicate, b.replicate);
  EXPECT_EQ(a.seed, b.seed);  // paired comparison across cells
  EXPECT_EQ(b.cell, 2);
  ASSERT_EQ(b.overrides.size(), 2u);
  EXPECT_EQ(b.overrides[0].value, "10");
  EXPECT_EQ(b.overrides[1].value, "1");
  EXPECT_TRUE(CheckSpec(spec).ok()) << CheckSpec(spec).message();
}

TEST(StudySpec, DrawsComeFromTheTrialsOwnStream) {
  StudySpec spec;
  spec.scenario = kStraight;
  spec.trials = 200;
  spec.varies = {ParseVary("encoder.slip_rate_per_m=uniform(0.1,0.3)").value(),
                 ParseVary("camera.fps=choice(4,5,6)").value()};
  std::set<std::string> fps;
  double lo = 1, hi = 0;
  for (int t = 0; t < spec.trials; ++t) {
    const TrialPlan p = PlanTrial(spec, t);
    ASSERT_EQ(p.overrides.size(), 2u);
    const double slip = std::stod(p.overrides[0].value);
    lo = std::min(lo, slip), hi = std::max(hi, slip);
    fps.insert(p.overrides[1].value);
    // The same trial draws the same values, whatever else was drawn before.
    EXPECT_EQ(PlanTrial(spec, t).overrides[0].value, p.overrides[0].value);
  }
  EXPECT_GE(lo, 0.1);
  EXPECT_LT(hi, 0.3);
  EXPECT_LT(lo, 0.12);
  EXPECT_GT(hi, 0.28);
  EXPECT_EQ(fps, (std::set<std::string>{"4", "5", "6"}));
  // Adding a varied key does not change the draws of the others.
  StudySpec more = spec;
  more.varies.insert(more.varies.begin(), ParseVary("camera.noise_sigma=normal(2,0.5)").value());
  EXPECT_EQ(PlanTrial(more, 5).overrides[1].value, PlanTrial(spec, 5).overrides[0].value);
}

TEST(StudySpec, RefusesWhatCannotMakeAScenario) {
  StudySpec spec;
  spec.scenario = kStraight;
  spec.sweeps = {ParseSweep("camera.fps=5,-1").value()};
  const core::Status s = CheckSpec(spec);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--sweep camera.fps=-1"), std::string::npos) << s.message();
  spec.sweeps = {ParseSweep("camera.fsp=5").value()};
  EXPECT_NE(CheckSpec(spec).message().find("unknown key"), std::string::npos);
  spec.sweeps.clear();
  spec.varies = {ParseVary("camera.fps=uniform(0,10)").value()};
  EXPECT_FALSE(CheckSpec(spec).ok());  // 0 Hz is out of range
  spec.varies = {ParseVary("seed=uniform(0,10)").value()};
  EXPECT_FALSE(CheckSpec(spec).ok());
  spec.varies.clear();
  spec.trials = 0;
  EXPECT_FALSE(CheckSpec(spec).ok());
}

TEST(StudySpec, IdentityChangesWithWhatMakesTheResults) {
  StudySpec a;
  a.scenario = kStraight;
  a.trials = 4;
  StudySpec b = a;
  EXPECT_EQ(StudyIdentity(a), StudyIdentity(b));
  b.base_seed = 2;
  EXPECT_NE(StudyIdentity(a), StudyIdentity(b));
  b = a;
  b.sets = {{"camera.fps", "10"}};
  EXPECT_NE(StudyIdentity(a), StudyIdentity(b));
  b = a;
  b.scenario = "";
  EXPECT_NE(StudyIdentity(a), StudyIdentity(b));
}

}  // namespace
}  // namespace trisense::eval
