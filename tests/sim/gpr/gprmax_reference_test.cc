// The fast GPR model against the FDTD reference of ../shared/data/gprmax
// (gprMax 3.1.7, 2D TMz, 1 mm cells): a 300 x 4 mm metal plate on concrete
// (eps_r 7, 0.005 S/m) and a rebar (radius 8 mm, centre 80 mm deep), antenna
// 20 mm above, 1.6 GHz, 8 ns, traces every 5 mm. The same measurements are
// made on both B-scans.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/gpr/gpr_model.h"
#include "sim/world/world.h"

namespace trisense::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(TRISENSE_SHARED_DIR) / "data" / "gprmax";

struct BScan {
  std::vector<double> x_m;
  std::vector<std::vector<double>> traces;
  double dt_ns = 0.0;
  double t0_ns = 0.0;
};

struct Findings {
  double edge50_left_m, edge50_right_m, ramp_width_m, rebar_apex_after_t0_ns;
};

// The mean trace of the bare deck (traces 8 to 15 cm from the plate, far from the rebar).
std::vector<double> BareDeckMean(const BScan& b) {
  std::vector<double> mean(b.traces[0].size(), 0.0);
  int bare = 0;
  for (size_t i = 0; i < b.x_m.size(); ++i) {
    if (b.x_m[i] <= 0.17) {
      for (size_t k = 0; k < mean.size(); ++k) mean[k] += b.traces[i][k];
      ++bare;
    }
  }
  for (double& m : mean) m /= bare;
  return mean;
}

// Early-time energy of each trace after removing the bare deck's mean trace.
std::vector<double> EarlyEnergy(const BScan& b) {
  const std::vector<double> mean = BareDeckMean(b);
  const int k0 = static_cast<int>((b.t0_ns - 0.4) / b.dt_ns);
  const int k1 = static_cast<int>((b.t0_ns + 0.8) / b.dt_ns);
  std::vector<double> energy;
  for (const auto& t : b.traces) {
    double e = 0.0;
    for (int k = k0; k <= k1; ++k) e += (t[k] - mean[k]) * (t[k] - mean[k]);
    energy.push_back(e);
  }
  return energy;
}

// Where `energy` crosses `level` between traces i (below) and the next (above) or back.
double Crossing(const BScan& b, const std::vector<double>& energy, double level, bool rising) {
  for (size_t i = 0; i + 1 < energy.size(); ++i) {
    const bool cross = rising ? (energy[i] < level && energy[i + 1] >= level)
                              : (energy[i] >= level && energy[i + 1] < level);
    if (cross)
      return b.x_m[i] +
             (level - energy[i]) / (energy[i + 1] - energy[i]) * (b.x_m[i + 1] - b.x_m[i]);
  }
  return NAN;
}

Findings Measure(const BScan& b) {
  Findings f;
  const std::vector<double> energy = EarlyEnergy(b);
  std::vector<double> on_plate;
  for (size_t i = 0; i < b.x_m.size(); ++i) {
    if (b.x_m[i] >= 0.33 && b.x_m[i] <= 0.47) on_plate.push_back(energy[i]);
  }
  std::sort(on_plate.begin(), on_plate.end());
  const double level = on_plate[on_plate.size() / 2];
  f.edge50_left_m = Crossing(b, energy, 0.5 * level, true);
  f.edge50_right_m = Crossing(b, energy, 0.5 * level, false);
  const double ramp_left =
      Crossing(b, energy, 0.9 * level, true) - Crossing(b, energy, 0.1 * level, true);
  const double ramp_right =
      Crossing(b, energy, 0.1 * level, false) - Crossing(b, energy, 0.9 * level, false);
  f.ramp_width_m = 0.5 * (ramp_left + ramp_right);
  // Rebar apex arrival: the energy centroid of the echo in the trace over the
  // bar, after removing the bare-deck mean (the echo's lobes are uneven in
  // the FDTD field, so its largest lobe is not its centre).
  size_t over = 0;
  for (size_t i = 0; i < b.x_m.size(); ++i) {
    if (std::abs(b.x_m[i] - 0.65) < std::abs(b.x_m[over] - 0.65)) over = i;
  }
  const std::vector<double> mean = BareDeckMean(b);
  const int k0 = static_cast<int>((b.t0_ns + 0.9) / b.dt_ns);
  const int k1 = static_cast<int>((b.t0_ns + 2.2) / b.dt_ns);
  double weighted = 0.0, total = 0.0;
  for (int k = k0; k <= k1; ++k) {
    const double e = std::pow(b.traces[over][k] - mean[k], 2);
    weighted += k * b.dt_ns * e;
    total += e;
  }
  f.rebar_apex_after_t0_ns = weighted / total - b.t0_ns;
  return f;
}

std::vector<std::vector<double>> ReadTraces(const fs::path& file, int traces, int samples) {
  std::ifstream in(file, std::ios::binary);
  std::vector<float> raw(static_cast<size_t>(traces) * samples);
  in.read(reinterpret_cast<char*>(raw.data()),
          static_cast<std::streamsize>(raw.size() * sizeof(float)));
  EXPECT_TRUE(in.good()) << file;
  std::vector<std::vector<double>> out;
  for (int i = 0; i < traces; ++i)
    out.emplace_back(raw.begin() + i * samples, raw.begin() + (i + 1) * samples);
  return out;
}

BScan LoadReference(const std::string& meta_file, const std::string& bscan_file,
                    nlohmann::json* meta) {
  std::ifstream mf(kDir / meta_file);
  *meta = nlohmann::json::parse(mf);
  BScan b;
  b.dt_ns = (*meta)["dt_ps"].get<double>() / 1000.0;
  b.t0_ns = (*meta)["t0_ns"].get<double>();
  b.x_m = (*meta)["x_mid_m"].get<std::vector<double>>();
  b.traces = ReadTraces(kDir / bscan_file, (*meta)["n_traces"].get<int>(),
                        (*meta)["n_samples"].get<int>());
  return b;
}

// The fast model set to a reference geometry; `with_plate` false removes the
// plate; the rebar only where the geometry has one.
BScan Model(const nlohmann::json& meta, bool with_plate, const GprCalibration& cal = {}) {
  const nlohmann::json& g = meta["geometry"];
  Scenario s;
  s.deck.length_m = 2.0;
  s.deck.width_m = 8.0;
  s.deck.eps_r = g["eps_r"].get<double>();
  s.deck.conductivity_s_per_m = g["sigma_S_per_m"].get<double>();
  s.deck.slab_thickness_m = 1.0;  // the reference is a half-space
  const auto plate_x = g["plate_x_m"].get<std::vector<double>>();
  if (with_plate) {
    // 2D: a plate long across the scan line.
    s.landmarks.push_back({0.5 * (plate_x[0] + plate_x[1]), 0.0, 0.0, plate_x[1] - plate_x[0], 6.0,
                           g["plate_thickness_m"].get<double>()});
  }
  std::vector<RebarBar> rebar;
  if (g.contains("rebar_x_m")) {
    const double radius = g["rebar_radius_m"].get<double>();
    rebar.push_back({false, g["rebar_x_m"].get<double>(),
                     g["rebar_centre_depth_m"].get<double>() - radius, 2.0 * radius});
  }
  const World world(s, rebar);
  s.gpr.samples = meta["n_samples"].get<int>();
  s.gpr.range_ns = s.gpr.samples * meta["dt_ps"].get<double>() / 1000.0;
  s.gpr.time_zero_ns = meta["t0_ns"].get<double>();
  s.gpr.center_freq_ghz = g["center_freq_ghz"].get<double>();
  s.gpr.antenna_height_m = g["antenna_height_m"].get<double>();
  s.gpr.tx_rx_offset_m = g["tx_rx_offset_m"].get<double>();
  const GprModel model(s.gpr, world, cal);
  BScan b;
  b.dt_ns = model.sample_interval_ns();
  b.t0_ns = s.gpr.time_zero_ns;
  b.x_m = meta["x_mid_m"].get<std::vector<double>>();
  std::vector<float> trace(s.gpr.samples);
  for (double x : b.x_m) {
    model.Trace({Eigen::Vector2d(x, 0.0), 0.0}, trace);
    b.traces.emplace_back(trace.begin(), trace.end());
  }
  return b;
}

class GprmaxReference : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kDir / "meta.json"))
        << "../shared/data/gprmax is part of every checkout";
    reference_ = LoadReference("meta.json", "plate_rebar_bscan.f32", &meta_);
  }
  nlohmann::json meta_;
  BScan reference_;
};

TEST_F(GprmaxReference, OurMeasurementsReproduceTheReferenceFindings) {
  const Findings f = Measure(reference_);
  const auto& findings = meta_["findings"];
  EXPECT_NEAR(f.edge50_left_m, findings["plate_bar_energy_50pct_m"][0].get<double>(), 0.0005);
  EXPECT_NEAR(f.edge50_right_m, findings["plate_bar_energy_50pct_m"][1].get<double>(), 0.0005);
  EXPECT_NEAR(f.ramp_width_m, findings["plate_bar_energy_10_90pct_ramp_width_m"].get<double>(),
              0.002);
  EXPECT_NEAR(f.rebar_apex_after_t0_ns, findings["rebar_apex_after_t0_ns"].get<double>(),
              reference_.dt_ns);
}

// The two early-time energy profiles across the plate, each over its own
// level on the plate, every 1 cm: R the reference, F the fast model, * both.
void PlotProfiles(const BScan& reference, const BScan& model) {
  const auto normalised = [](std::vector<double> e) {
    std::vector<double> sorted = e;
    std::sort(sorted.begin(), sorted.end());
    const double top = sorted[sorted.size() * 9 / 10];
    for (double& v : e) v /= top;
    return e;
  };
  const std::vector<double> r = normalised(EarlyEnergy(reference)),
                            f = normalised(EarlyEnergy(model));
  constexpr int kWidth = 50;
  std::printf("x m     ref   fast  0%*s100 %%\n", kWidth - 1, "");
  double next = reference.x_m.front();
  for (size_t i = 0; i < reference.x_m.size(); ++i) {
    if (reference.x_m[i] + 1e-9 < next) continue;
    next += 0.01;
    std::string line(kWidth + 1, ' ');
    const int cr = std::clamp(static_cast<int>(std::lround(r[i] * kWidth)), 0, kWidth);
    const int cf = std::clamp(static_cast<int>(std::lround(f[i] * kWidth)), 0, kWidth);
    line[cr] = 'R';
    line[cf] = cf == cr ? '*' : 'F';
    std::printf("%.3f  %4.2f  %4.2f  |%s\n", reference.x_m[i], r[i], f[i], line.c_str());
  }
}

TEST_F(GprmaxReference, FastModelMatchesTheReference) {
  const Findings ref = Measure(reference_);
  const BScan fast = Model(meta_, true);
  const Findings model = Measure(fast);
  PlotProfiles(reference_, fast);
  std::printf("                      reference   fast model\n");
  std::printf("50%% energy, left m    %.4f      %.4f\n", ref.edge50_left_m, model.edge50_left_m);
  std::printf("50%% energy, right m   %.4f      %.4f\n", ref.edge50_right_m, model.edge50_right_m);
  std::printf("10-90%% ramp, m        %.4f      %.4f\n", ref.ramp_width_m, model.ramp_width_m);
  std::printf("rebar apex - t0, ns   %.4f      %.4f\n", ref.rebar_apex_after_t0_ns,
              model.rebar_apex_after_t0_ns);
  EXPECT_NEAR(model.edge50_left_m, ref.edge50_left_m, 0.002);
  EXPECT_NEAR(model.edge50_right_m, ref.edge50_right_m, 0.002);
  EXPECT_NEAR(model.ramp_width_m, ref.ramp_width_m, 0.3 * ref.ramp_width_m);
  EXPECT_NEAR(model.rebar_apex_after_t0_ns, ref.rebar_apex_after_t0_ns, 2.0 * reference_.dt_ns);
}

// Under the plate, the rebar's hyperbola returns a fraction of its energy
// (the reference: 5 to 18 %).
TEST_F(GprmaxReference, PlateShadowsTheRebar) {
  const BScan with = Model(meta_, true);
  const BScan without = Model(meta_, false);
  const double rebar_x = meta_["geometry"]["rebar_x_m"].get<double>();
  const double depth = meta_["geometry"]["rebar_centre_depth_m"].get<double>() -
                       meta_["geometry"]["rebar_radius_m"].get<double>();
  const double n = std::sqrt(meta_["geometry"]["eps_r"].get<double>());
  const double h = meta_["geometry"]["antenna_height_m"].get<double>();
  double e_with = 0.0, e_without = 0.0;
  for (size_t i = 0; i < with.x_m.size(); ++i) {
    const double x = with.x_m[i] - rebar_x;
    if (with.x_m[i] < 0.35 || with.x_m[i] > 0.50) continue;  // well under the plate
    const double t = with.t0_ns + 2 * h / kSpeedOfLightMPerNs +
                     2 * std::hypot(depth, x) * n / kSpeedOfLightMPerNs;
    for (int k = static_cast<int>((t - 0.3) / with.dt_ns);
         k <= static_cast<int>((t + 0.3) / with.dt_ns); ++k) {
      // The hyperbola alone: the trace minus the same trace without the rebar's time window is
      // not available, so compare the two models' energies in the hyperbola's window, where
      // nothing else arrives.
      e_with += with.traces[i][k] * with.traces[i][k];
      e_without += without.traces[i][k] * without.traces[i][k];
    }
  }
  const double ratio = e_with / e_without;
  std::printf("rebar energy under the plate / without the plate: %.3f\n", ratio);
  EXPECT_GT(ratio, 0.05);
  EXPECT_LT(ratio, 0.18);
}

// The second geometry: 0.9 GHz, antenna 50 mm up, eps_r 5.5, Tx-Rx 50 mm,
// 61 traces across one edge of a 200 mm plate (plate200_meta.json), measured
// as its findings are: the early-time energy (window t_p -/+ 1/f_c after t0,
// t_p the peak of the mean on-plate difference from the bare deck's trace),
// over its mean 50-150 mm inside the edge.
struct EdgeFindings {
  double edge50_outside_mm, ramp_width_m;
};

EdgeFindings MeasureEdge(const BScan& b, const std::vector<double>& bare, double edge_x_m,
                         double freq_ghz) {
  const auto inside = [&](size_t i) {
    return b.x_m[i] >= edge_x_m + 0.05 - 1e-9 && b.x_m[i] <= edge_x_m + 0.15 + 1e-9;
  };
  std::vector<double> mean_diff(bare.size(), 0.0);
  for (size_t i = 0; i < b.x_m.size(); ++i) {
    if (!inside(i)) continue;
    for (size_t k = 0; k < bare.size(); ++k) mean_diff[k] += b.traces[i][k] - bare[k];
  }
  const int k0 = static_cast<int>(b.t0_ns / b.dt_ns);
  int kp = k0;
  for (int k = k0; k < static_cast<int>(bare.size()); ++k) {
    if (std::abs(mean_diff[k]) > std::abs(mean_diff[kp])) kp = k;
  }
  const int half = static_cast<int>(1.0 / freq_ghz / b.dt_ns);
  std::vector<double> energy;
  double level = 0.0;
  int on = 0;
  for (size_t i = 0; i < b.x_m.size(); ++i) {
    double e = 0.0;
    for (int k = kp - half; k <= kp + half; ++k) e += std::pow(b.traces[i][k] - bare[k], 2);
    energy.push_back(e);
    if (inside(i)) level += e, ++on;
  }
  level /= on;
  EdgeFindings f;
  f.edge50_outside_mm = 1000.0 * (edge_x_m - Crossing(b, energy, 0.5 * level, true));
  f.ramp_width_m = Crossing(b, energy, 0.9 * level, true) - Crossing(b, energy, 0.1 * level, true);
  return f;
}

TEST(GprmaxReferenceEdge, FastModelMatchesTheSecondGeometry) {
  nlohmann::json meta;
  const BScan reference = LoadReference("plate200_meta.json", "plate200_edge_bscan.f32", &meta);
  const double edge = meta["geometry"]["plate_x_m"][0].get<double>();
  const double freq = meta["geometry"]["center_freq_ghz"].get<double>();
  const std::vector<double> bare =
      ReadTraces(kDir / "plate200_bare_mean.f32", 1, meta["n_samples"].get<int>())[0];
  const EdgeFindings ref = MeasureEdge(reference, bare, edge, freq);
  const auto& findings = meta["findings"];
  // Our measurement reproduces the reference's own findings.
  EXPECT_NEAR(ref.edge50_outside_mm,
              findings["plate_bar_energy_50pct_offset_outside_mm"].get<double>(), 0.5);
  EXPECT_NEAR(ref.ramp_width_m, findings["plate_bar_energy_10_90pct_ramp_width_m"].get<double>(),
              0.002);
  const BScan fast = Model(meta, true);
  const EdgeFindings model = MeasureEdge(fast, Model(meta, false).traces[0], edge, freq);
  std::printf("                      reference   fast model\n");
  std::printf("50%% energy outside mm  %6.2f      %6.2f\n", ref.edge50_outside_mm,
              model.edge50_outside_mm);
  std::printf("10-90%% ramp, m        %.4f      %.4f\n", ref.ramp_width_m, model.ramp_width_m);
  // The same bounds as at 1.6 GHz for the crossing; the ramp, which the
  // wavelength alone would make 78 mm, within 10 %.
  EXPECT_NEAR(model.edge50_outside_mm, ref.edge50_outside_mm, 2.0);
  EXPECT_NEAR(model.ramp_width_m, ref.ramp_width_m, 0.1 * ref.ramp_width_m);
}

}  // namespace
}  // namespace trisense::sim
