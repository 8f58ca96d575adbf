#pragma once
// The ablation study on one scenario over consecutive seeds: each seed's
// fusion scored stage by stage (global scale from the first and last plate,
// local scale, + optimisation, + re-sync) and fused again with the plate
// size. It is a study like any other (`montecarlo` with the sweep
// fusion.use_plate_size=false,true: the same trials.jsonl, resume, summary
// and success rate), tabulated per variant in DIR/ablation.md and per seed in
// DIR/ablation.csv. One command: `trisense ablation`.

#include <string>

#include "core/io/status.h"
#include "eval/study/montecarlo.h"

namespace trisense::core {
struct FusionRun;
}

namespace trisense::eval {

// The ablation's global-scale variant, off the production path: an
// AfterStageFn (core/fusion/pipeline.h) that, after the correspondence
// stage, scales a copy of the state by one scale from the first and last
// TSSM and records its TSSMs in fusion.json (stages.global_scale.tssms,
// which metrics.json's e_tri_pct_by_stage.global_scale scores); the fusion
// goes on unchanged. Each ablation trial runs with it
// (`trisense run --global-scale-variant`).
bool RecordGlobalScaleVariant(const char* stage, core::FusionRun& run);

struct AblationOutcome {
  StudyOutcome study;
  std::string table;  // ablation.md
};

// `options.spec` gives the scenario, the overrides, the number of seeds
// (trials) and the first seed (base_seed); the sweep and the seed rule are
// the ablation's own.
core::Expected<AblationOutcome> RunAblation(MonteCarloOptions options);

}  // namespace trisense::eval
