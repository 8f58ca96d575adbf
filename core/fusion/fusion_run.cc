#include "core/fusion/fusion_run.h"

#include <cmath>
#include <map>

#include "core/scale/local_scale.h"

namespace trisense::core {

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void Warn(FusionRun& r, const std::string& warning) { r.warnings.push_back(warning); }

std::vector<Rigid3d> FramePoses(const State& s, std::vector<char>* has) {
  std::vector<Rigid3d> poses(s.track_of_frame.size());
  has->assign(s.track_of_frame.size(), 0);
  for (size_t f = 0; f < s.track_of_frame.size(); ++f) {
    if (s.track_of_frame[f] >= 0) {
      poses[f] = s.track.cam_from_world[s.track_of_frame[f]];
      (*has)[f] = 1;
    }
  }
  return poses;
}

void Refresh(State& s, double max_shift_s) {
  std::vector<char> has;
  TriangulatePlates(s.plates, FramePoses(s, &has));
  const std::vector<Crossing> crossings =
      FindCrossings(s.plates, s.track, s.rig.cam_from_gpr, s.metres_per_unit);
  for (Tssm& t : s.tssms) {
    const Crossing* best = nullptr;
    for (const Crossing& c : crossings) {
      if (c.plate != t.crossing.plate || c.side != t.crossing.side ||
          c.entering != t.crossing.entering)
        continue;
      if (!best || std::abs(c.t_s - t.crossing.t_s) < std::abs(best->t_s - t.crossing.t_s))
        best = &c;
    }
    if (best && std::abs(best->t_s - t.crossing.t_s) < max_shift_s) t.crossing = *best;
  }
}

std::vector<Tssm> GlobalScaleTssms(const FusionRun& r) {
  State global = r.s;
  ApplyScales(EstimateGlobalScale(global.tssms, GprTrack(global.track, global.rig.cam_from_gpr,
                                                         global.metres_per_unit)),
              global.track, global.points, global.anchor);
  global.metres_per_unit = 1.0;
  Refresh(global, r.options.correspondence.refresh_max_shift_s);
  return global.tssms;
}

void PatternConstraints(const State& s, std::vector<Eigen::Vector3d>* xyz,
                        std::vector<TrackObservation>* obs,
                        std::vector<PatternDistance>* distances) {
  const double cell = s.rig.landmarks.checker_cell_m;
  std::vector<int> slot(s.plates.points.size(), -1);
  for (const PlateEdges& plate : s.plates.plates) {
    for (int side = 0; side < 4; ++side) {
      const EdgePoint& corner = s.plates.points[plate.corner_point[side]];
      const EdgeLine& edge = plate.edges[side];
      if (!edge.valid || !corner.valid) continue;
      std::vector<std::pair<int, int>> on_edge;  // (cell index, point)
      for (size_t i = 0; i < s.plates.points.size(); ++i) {
        const EdgePoint& p = s.plates.points[i];
        if (p.plate != plate.id || p.side != side || !p.valid) continue;
        const int index =
            static_cast<int>(std::lround(edge.direction.dot(p.xyz - corner.xyz) / cell));
        if (index <= 0) continue;
        if (slot[i] < 0) {
          slot[i] = static_cast<int>(xyz->size());
          xyz->push_back(p.xyz);
          for (size_t v = 0; v < p.frames.size(); ++v) {
            const int k = s.track_of_frame[p.frames[v]];
            if (k >= 0) obs->push_back({k, slot[i], p.normalized[v], 1.0});
          }
        }
        on_edge.push_back({index, slot[i]});
      }
      for (size_t a = 0; a < on_edge.size(); ++a) {
        for (size_t b = a + 1; b < on_edge.size(); ++b) {
          const int cells = std::abs(on_edge[a].first - on_edge[b].first);
          if (cells > 0)
            distances->push_back(
                {on_edge[a].second, on_edge[b].second, cells * cell, 4 * plate.id + side});
        }
      }
    }
  }
}

PlateScaleSpread PlateSizeScaleSigma(const std::vector<Eigen::Vector3d>& xyz,
                                     const std::vector<PatternDistance>& distances) {
  std::map<int, std::pair<double, double>> edges;  // edge -> (map length, nominal length)
  for (const PatternDistance& d : distances) {
    auto& [measured, nominal] = edges[d.edge];
    measured += (xyz[d.a] - xyz[d.b]).norm();
    nominal += d.distance_m;
  }
  PlateScaleSpread spread;
  spread.edges = static_cast<int>(edges.size());
  if (spread.edges < 2) return spread;
  double sum_w = 0.0, sum_w_sq = 0.0, measured = 0.0;
  for (const auto& [edge, e] : edges) {
    sum_w += e.second;
    sum_w_sq += e.second * e.second;
    measured += e.first;
  }
  const double mean = measured / sum_w;  // map units per metre
  double scatter = 0.0;                  // weighted, relative
  for (const auto& [edge, e] : edges)
    scatter += e.second * std::pow(e.first / e.second / mean - 1.0, 2);
  spread.effective_edges = sum_w * sum_w / sum_w_sq;
  // The weighted variance, unbiased for the effective number of edges.
  const double variance = scatter / sum_w * spread.effective_edges / (spread.effective_edges - 1.0);
  spread.sigma = std::sqrt(variance / spread.effective_edges);
  return spread;
}

// What an external SLAM import brought: the fusion's inputs from it.
json ImportJson(const VoResult& vo) {
  int posed = 0, observed = 0, first = -1;
  size_t observations = 0;
  for (size_t f = 0; f < vo.frames.size(); ++f) {
    posed += vo.frames[f].has_pose();
    if (first < 0 && vo.frames[f].has_pose()) first = static_cast<int>(f);
    observed += !vo.frames[f].observations.empty();
    observations += vo.frames[f].observations.size();
  }
  return {{"system", vo.system},
          {"frames_posed", posed},
          {"frames_with_observations", observed},
          {"observations", observations},
          {"map_points", vo.points.size()},
          {"first_posed_frame", first}};
}

// Each merge of two maps and each loop closed: where, what it tied, by how much.
json JoinsJson(const std::vector<MapJoin>& joins) {
  json out = json::array();
  for (const MapJoin& j : joins) {
    out.push_back({{"kind", j.kind},
                   {"frame", j.frame},
                   {"with_frame", j.with_frame},
                   {"frames_before", j.frames_before},
                   {"frames_after", j.frames_after},
                   {"correction", j.correction},
                   {"scale", j.scale},
                   {"wall_s", j.seconds}});
  }
  return out;
}

json VoJson(const VoStats& s, bool imported) {
  json lost = json::array();
  for (const auto& [a, b] : s.lost_spans) lost.push_back({a, b});
  return {{"source", imported ? "import" : "trisense"},
          {"frames", s.frames},
          {"frames_tracked", s.tracked},
          // What an import does not say is unknown, not zero.
          {"keyframes", imported ? json(nullptr) : json(s.keyframes)},
          {"points", s.points},
          {"initializations", imported ? json(nullptr) : json(s.initializations)},
          {"relocalizations", imported ? json(nullptr) : json(s.relocalizations)},
          {"place_recognitions", imported ? json(nullptr) : json(s.place_recognitions)},
          {"maps_started", imported ? json(nullptr) : json(s.maps_started)},
          {"maps_merged", imported ? json(nullptr) : json(s.maps_merged)},
          {"loops_closed", imported ? json(nullptr) : json(s.loops_closed)},
          {"map_frames", s.map_frames},
          {"joins", JoinsJson(s.joins)},
          {"lost_spans", lost},
          {"extract_wall_s", s.extract_wall_s},
          {"track_wall_s", s.track_wall_s},
          {"mapping_wall_s", s.mapping_wall_s},
          {"global_ba_wall_s", s.global_ba_wall_s},
          {"ba_solves", imported ? json(nullptr) : json(s.ba_solves)},
          {"ba_outliers_removed", imported ? json(nullptr) : json(s.ba_outliers_removed)},
          {"ba_wall_s", s.ba_wall_s},
          {"lens", imported ? json(nullptr)
                            : json{{"k1_calibrated", s.k1_calibrated},
                                   {"k1_refined", s.k1_refined},
                                   {"k2_calibrated", s.k2_calibrated},
                                   {"k2_refined", s.k2_refined},
                                   {"dome_before", s.dome_before},
                                   {"dome_after", s.dome_after},
                                   {"refinements", s.lens_refinements},
                                   {"wall_s", s.lens_wall_s}}},
          {"wall_s", s.wall_s}};
}

json TssmJson(const std::vector<Tssm>& tssms) {
  json out = json::array();
  for (const Tssm& t : tssms) {
    out.push_back({{"p", t.p},
                   {"l_m", t.l_m},
                   {"scan", t.scan},
                   {"t_s", t.crossing.t_s},
                   {"plate", t.crossing.plate},
                   {"edge", t.crossing.plate * 4 + t.crossing.side},
                   {"entering", t.crossing.entering},
                   {"gpr_m", {t.crossing.gpr.x(), t.crossing.gpr.y(), t.crossing.gpr.z()}}});
  }
  return out;
}

// One solve of eq. (10), as fusion.json reports it.
json StepJson(const ContinuationStep& st, bool stalled) {
  return {{"alpha", st.alpha},
          {"beta", st.beta},
          {"iterations", st.iterations},
          {"rejected_steps", st.rejected_steps},
          {"function_tolerance", st.function_tolerance},
          {"solver", st.solver},
          {"relative_terms", st.relative_terms},
          {"initial_cost", st.initial_cost},
          {"final_cost", st.final_cost},
          {"max_g", st.max_g},
          {"rms_f", st.rms_f},
          {"kappa", st.kappa},
          {"wall_s", st.seconds},
          {"termination", st.termination},
          {"finished_by", st.finished_by},
          {"stalled", stalled}};
}

}  // namespace trisense::core
