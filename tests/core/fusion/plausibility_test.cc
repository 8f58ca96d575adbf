// The plausibility stage against hand-made tracks: the fused track between
// two TSSMs of one plate agrees with the encoder (passes), weaves so that
// the wheel runs 13 % further than the chord (passes: the encoder is
// compared with the arc), folds back with the right length (fails: the
// fold), or runs too long (fails: the length); a disagreement within the
// tolerance (10 %, 5 cm, or 4 sigmas of the wheel's known noise) passes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "core/fusion/fusion_run.h"
#include "core/fusion/stages.h"

namespace trisense::core {
namespace {

// A camera track every 0.1 m of `x(k)` along W's x axis, the GPR origin at
// the camera (identity extrinsic), and the two TSSMs of plate 0 at track
// points 2 (entering) and 8 (leaving) with encoder readings 1.0 and 1.0 + l.
struct Survey {
  FusionOptions options;
  StageProgressFn progress;
  FusionRun run{"dataset", options, progress, "fused"};

  // `y(k)`: the track's offset across W's x axis (a weaving cart).
  Survey(
      const std::function<double(int)>& x, double encoder_m,
      const std::function<double(int)>& y = [](int) { return 0.0; }) {
    run.s.rig.cam_from_gpr = Rigid3d();
    run.scans_per_m = 400.0;  // a TSSM's edge: 0.7 mm of scan spacing
    run.s.camera.fx = 500.0;
    for (int k = 0; k <= 10; ++k) {
      run.s.track.frame.push_back(k);
      run.s.track.t_s.push_back(0.25 * k);
      run.s.track.cam_from_world.push_back(
          Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-x(k), -y(k), 0.0)));
    }
    for (int i = 0; i < 2; ++i) {
      Tssm t;
      t.p = i + 1;
      t.crossing.plate = 0;
      t.crossing.k = i == 0 ? 2 : 8;
      t.crossing.entering = i == 0;
      t.crossing.gpr = Eigen::Vector3d(x(t.crossing.k), y(t.crossing.k), 0.0);
      t.l_m = 1.0 + i * encoder_m;
      run.s.tssms.push_back(t);
    }
  }

  // The stage's reason to stop, "" when the fusion goes on.
  std::string Check() {
    for (const FusionStage& stage : FusionStages()) {
      if (std::string(stage.name) != "plausibility") continue;
      const StageOutcome outcome = stage.run(run).value();
      return outcome.goes_on() ? "" : outcome.stop_reason();
    }
    ADD_FAILURE() << "no plausibility stage";
    return "";
  }
};

double Straight(int k) { return 0.1 * k; }
double Folded(int k) { return k <= 5 ? 0.1 * k : 0.5 - 0.1 * (k - 5); }

TEST(Plausibility, AStraightTrackThatAgreesWithTheEncoderPasses) {
  Survey survey(Straight, 0.6);
  EXPECT_EQ(survey.Check(), "");
  EXPECT_LT(survey.run.stages["plausibility"]["worst_disagreement"].get<double>(), 1e-9);
  EXPECT_NEAR(survey.run.stages["plausibility"]["segments"][0]["straight_m"].get<double>(), 0.6,
              1e-9);
}

TEST(Plausibility, ATrackFoldedBackAcrossAPlateFails) {
  Survey survey(Folded, 0.6);  // 0.6 m of track, as the encoder says, but 0.2 m apart
  const std::string reason = survey.Check();
  EXPECT_NE(reason.find("the fused track folds back by 0.300 m across the plate between TSSMs 1 "
                        "and 2 (0.600 m of track, 0.600 m of encoder)"),
            std::string::npos)
      << reason;
}

// A weaving cart: 0.1 m forward and 0.05 m across at each step, the side
// changing every step. Its wheel runs 0.671 m over a 0.6 m chord (12 %
// more, beyond the 10 % tolerance): the encoder agrees with that arc.
double Weave(int k) { return k % 2 == 0 ? 0.0 : 0.05; }

TEST(Plausibility, AWeavingCartIsComparedWithItsArc) {
  const double arc = 6 * std::hypot(0.1, 0.05);
  Survey survey(Straight, arc, Weave);
  EXPECT_EQ(survey.Check(), "");
  const auto& segment = survey.run.stages["plausibility"]["segments"][0];
  EXPECT_NEAR(segment["track_m"].get<double>(), arc, 1e-9);
  EXPECT_NEAR(segment["straight_m"].get<double>(), 0.6, 1e-9);
  EXPECT_NEAR(segment["fold_back_m"].get<double>(), 0.0, 1e-9);
  Survey off(Straight, 0.6, Weave);  // an encoder that read the chord: 7 cm and 11 % short
  EXPECT_NE(off.Check().find("0.671 m of track, 0.600 m of encoder"), std::string::npos);
}

TEST(Plausibility, ATrackTwiceTheEncodersLengthFails) {
  Survey survey(Straight, 0.3);
  EXPECT_NE(survey.Check().find("0.600 m of track, 0.300 m of encoder"), std::string::npos);
}

TEST(Plausibility, ADisagreementWithinTheToleranceIsASlip) {
  Survey survey(Straight, 0.56);  // 4 cm: under max(5 cm, 10 % of 0.56 m)
  EXPECT_EQ(survey.Check(), "");
  survey.options.plausibility.max_disagreement = 0.05;  // tighter: 4 cm is too much
  survey.options.plausibility.min_tolerance_m = 0.01;
  EXPECT_NE(survey.Check(), "");
}

// A wheel known to slip a lot (rig.yaml's walk sigma) may be off by more
// than 10 %: a 7.5 cm slip across a 0.6 m plate is its noise, not a lost scale.
TEST(Plausibility, TheToleranceGrowsWithTheEncodersKnownNoise) {
  Survey survey(Straight, 0.675);  // 7.5 cm over: more than max(5 cm, 10 %)
  EXPECT_NE(survey.Check(), "");
  survey.run.s.rig.encoder_walk_sigma_m_per_sqrt_m = 0.034;  // 2.6 cm over 0.6 m: 4 sigma 10 cm
  EXPECT_EQ(survey.Check(), "");
  survey.options.plausibility.encoder_sigmas = 2.0;
  EXPECT_NE(survey.Check(), "");
}

}  // namespace
}  // namespace trisense::core
