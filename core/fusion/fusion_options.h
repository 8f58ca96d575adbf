#pragma once
// The fusion's configuration: every parameter of every stage, one key each
// (`vo.extractor.features`, `optimize.beta_max`, ...), with its unit, default
// and range. The same keys are `fusion.KEY` in a scenario (`--set`, study
// sweeps), a `fuse --config` file (nested maps or dotted keys) and
// fused/fusion_config.yaml, which `fuse --config` reads back to reproduce a run.

#include <filesystem>
#include <string>
#include <vector>

#include "core/correspondence/correspondence.h"
#include "core/fusion/map_export.h"
#include "core/gpr_events/gpr_events.h"
#include "core/image_edges/plate_detector.h"
#include "core/io/option_keys.h"
#include "core/io/status.h"
#include "core/optimize/fusion_optimizer.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

// The fused track between consecutive TSSMs may disagree with the encoder by
// this share of the encoder's distance, or by min_tolerance_m, or by
// encoder_sigmas of the encoder's own noise over the segment (its TSSMs'
// edges and the wheel's random walk, rig.yaml), whichever is most; more fails
// the run (its scale is lost).
struct PlausibilityOptions {
  double max_disagreement = 0.1;
  double min_tolerance_m = 0.05;
  double encoder_sigmas = 4.0;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"max_disagreement", "",
       "largest share by which the track between TSSMs may differ from the encoder", 0.001, 10},
      o.max_disagreement);
    v({"min_tolerance_m", "m", "but never less than this", 0.0, 100}, o.min_tolerance_m);
    v({"encoder_sigmas", "",
       "nor less than this many sigmas of the encoder's noise over the segment (slips, edges)", 0.0,
       100},
      o.encoder_sigmas);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct FusionOptions {
  VoOptions vo;
  std::string vo_import;        // folder with an external SLAM result; empty: run trisense's VO
  bool use_plate_size = false;  // the catalogue's nominal plate size as a metric constraint
  GprEventOptions gpr_events;
  PlateDetectorOptions image_edges;
  CorrespondenceOptions correspondence;
  PenalisedFusionOptions optimize;  // the penalised optimisation and its continuation
  PlausibilityOptions plausibility;
  MapExportOptions export_map;  // which map points landmarks.ply holds

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v.Group("vo", o.vo);
    v({"vo_import", "", "folder of an external SLAM result (empty: trisense's VO)"}, o.vo_import);
    v({"use_plate_size", "", "nominal plate size as a metric constraint"}, o.use_plate_size);
    v.Group("gpr_events", o.gpr_events);
    v.Group("image_edges", o.image_edges);
    v.Group("correspondence", o.correspondence);
    v.Group("optimize", o.optimize);
    v.Group("plausibility", o.plausibility);
    v.Group("export", o.export_map);
  }
  Status Check() const { return CheckOptions(*this); }
};

// Sets one key from YAML text (`value` as in `--set`); the error names the key.
Status SetFusionKey(FusionOptions* options, const std::string& key, const std::string& value);

// Reads a fusion config (every key optional, nested or dotted); the error
// names the file, line and key. The result has passed Check().
Expected<FusionOptions> ReadFusionOptions(const std::filesystem::path& path);

// Every key with its value, as nested YAML that ReadFusionOptions reads back
// to the same options.
std::string FormatFusionOptions(const FusionOptions& options);

struct FusionKeyDoc {
  std::string key, type, default_value, unit, description;
};
// Every key, its type, default, unit and meaning (with its range).
std::vector<FusionKeyDoc> FusionKeyDocs();

}  // namespace trisense::core
