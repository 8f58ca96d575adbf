#include "core/io/rig.h"

#include <cmath>
#include <tuple>
#include <utility>

#include "core/io/csv.h"
#include "core/io/yaml_util.h"

namespace trisense::core {

namespace {

std::string List(std::initializer_list<double> values) {
  std::string out = "[";
  for (double v : values) out += (out.size() > 1 ? ", " : "") + FormatDouble(v);
  return out + "]";
}

Expected<GprAntenna> ReadGprAntenna(const std::string& file, const YAML::Node& gpr) {
  if (!gpr.IsMap()) return Status::Error(YamlWhere(file, gpr, "gpr") + ": expected a map");
  TS_RETURN_IF_ERROR(
      CheckYamlKeys(file, gpr, {"antenna_height_m", "tx_rx_offset_m", "center_freq_ghz"}, "gpr"));
  GprAntenna a;
  struct Field {
    const char* key;
    double* value;
    double lo, hi;
    bool required;
  };
  for (const Field& f : {Field{"antenna_height_m", &a.height_m, 0.0, 1.0, true},
                         Field{"tx_rx_offset_m", &a.tx_rx_offset_m, 0.0, 1.0, true},
                         Field{"center_freq_ghz", &a.center_freq_ghz, 0.01, 20.0, false}}) {
    if (!gpr[f.key] && !f.required) continue;
    Expected<double> v = YamlDouble(file, gpr, f.key);
    if (!v.ok()) return v.status();
    if (!(*v >= f.lo && *v <= f.hi))
      return Status::Error(YamlWhere(file, gpr[f.key], std::string("gpr.") + f.key) +
                           ": must be in [" + FormatDouble(f.lo) + ", " + FormatDouble(f.hi) + "]");
    *f.value = *v;
  }
  return a;
}

}  // namespace

std::string FormatRig(const Rig& rig) {
  const Eigen::Vector3d& t = rig.cam_from_gpr.translation;
  const Eigen::Quaterniond& q = rig.cam_from_gpr.rotation;
  std::string out =
      "# camera-GPR extrinsics from calibration: x_in_cam = T_cam_from_gpr * x_in_gpr\n";
  out += "T_cam_from_gpr:\n";
  out += "  translation_m: " + List({t.x(), t.y(), t.z()}) + "\n";
  out += "  rotation_xyzw: " + List({q.x(), q.y(), q.z(), q.w()}) + "\n";
  if (rig.cam_from_gpr_sigma_m > 0.0 || rig.cam_from_gpr_sigma_rad > 0.0) {
    out += "  # the calibration's 1 sigma: per axis of the translation, about each axis\n";
    out += "  sigma_translation_m: " + FormatDouble(rig.cam_from_gpr_sigma_m) + "\n";
    out +=
        "  sigma_rotation_deg: " + FormatDouble(rig.cam_from_gpr_sigma_rad * 180.0 / M_PI) + "\n";
  }
  out += "landmarks:\n";
  const auto& c = rig.landmarks.top_colors_rgb;
  out += "  top_colors_rgb: [" + List({double(c[0][0]), double(c[0][1]), double(c[0][2])}) + ", " +
         List({double(c[1][0]), double(c[1][1]), double(c[1][2])}) + "]\n";
  out += "  checker_cell_m: " + FormatDouble(rig.landmarks.checker_cell_m) + "\n";
  out += "  dot_diameter_m: " + FormatDouble(rig.landmarks.dot_diameter_m) + "\n";
  out += "  plate_types:";
  if (rig.landmarks.plate_types.empty()) out += " []";
  out += "\n";
  for (const PlateType& p : rig.landmarks.plate_types) {
    out += "    - {length_m: " + FormatDouble(p.length_m) +
           ", width_m: " + FormatDouble(p.width_m) + "}\n";
  }
  out +=
      "# the wheel's calibration: 1 sigma of its scale (relative) and of its random\n"
      "# error, which grows with the square root of the travel (slips and skids),\n"
      "# on the straights and in turns\n";
  out += "encoder:\n  scale_sigma: " + FormatDouble(rig.encoder_scale_sigma) +
         "\n  walk_sigma_m_per_sqrt_m: " + FormatDouble(rig.encoder_walk_sigma_m_per_sqrt_m) +
         "\n  turn_walk_sigma_m_per_sqrt_m: " +
         FormatDouble(rig.encoder_turn_walk_sigma_m_per_sqrt_m) + "\n";
  if (rig.gpr_antenna) {
    const GprAntenna& a = *rig.gpr_antenna;
    out += "# the GPR antenna: height above the deck, transmitter-receiver spacing\n";
    out += "gpr:\n  antenna_height_m: " + FormatDouble(a.height_m) +
           "\n  tx_rx_offset_m: " + FormatDouble(a.tx_rx_offset_m) + "\n";
    if (a.center_freq_ghz > 0.0)
      out += "  center_freq_ghz: " + FormatDouble(a.center_freq_ghz) + "\n";
  }
  return out;
}

namespace {

// `encoder:` (optional): the wheel's calibration.
Status ReadEncoderSigmas(const std::string& file, const YAML::Node& enc, Rig* out) {
  Rig& rig = *out;
  if (!enc.IsMap()) return Status::Error(YamlWhere(file, enc, "encoder") + ": expected a map");
  TS_RETURN_IF_ERROR(CheckYamlKeys(
      file, enc, {"scale_sigma", "walk_sigma_m_per_sqrt_m", "turn_walk_sigma_m_per_sqrt_m"},
      "encoder"));
  const std::pair<const char*, double*> sigmas[] = {
      {"scale_sigma", &rig.encoder_scale_sigma},
      {"walk_sigma_m_per_sqrt_m", &rig.encoder_walk_sigma_m_per_sqrt_m},
      {"turn_walk_sigma_m_per_sqrt_m", &rig.encoder_turn_walk_sigma_m_per_sqrt_m}};
  for (const auto& [key, value] : sigmas) {
    if (!enc[key]) continue;
    Expected<double> sigma = YamlDouble(file, enc, key);
    if (!sigma.ok()) return sigma.status();
    if (*sigma < 0.0 || *sigma > 0.5)
      return Status::Error(YamlWhere(file, enc[key], std::string("encoder.") + key) +
                           ": must be in [0, 0.5]");
    *value = *sigma;
  }
  return Status::Ok();
}

// `T_cam_from_gpr:` the extrinsics and, optionally, their 1 sigma.
Status ReadExtrinsics(const std::string& file, const YAML::Node& extr, Rig* out) {
  Rig& rig = *out;
  if (!extr || !extr.IsMap()) return Status::Error(file + ": T_cam_from_gpr: missing");
  TS_RETURN_IF_ERROR(CheckYamlKeys(
      file, extr, {"translation_m", "rotation_xyzw", "sigma_translation_m", "sigma_rotation_deg"},
      "T_cam_from_gpr"));
  for (const auto& [key, limit, scale, value] :
       {std::tuple{"sigma_translation_m", 0.5, 1.0, &rig.cam_from_gpr_sigma_m},
        std::tuple{"sigma_rotation_deg", 20.0, M_PI / 180.0, &rig.cam_from_gpr_sigma_rad}}) {
    if (!extr[key]) continue;
    Expected<double> sigma = YamlDouble(file, extr, key);
    if (!sigma.ok()) return sigma.status();
    if (*sigma < 0.0 || *sigma > limit)
      return Status::Error(YamlWhere(file, extr[key], std::string("T_cam_from_gpr.") + key) +
                           ": must be in [0, " + FormatDouble(limit) + "]");
    *value = *sigma * scale;
  }
  Expected<std::vector<double>> t = YamlDoubles(file, extr, "translation_m", 3);
  if (!t.ok()) return t.status();
  Expected<std::vector<double>> q = YamlDoubles(file, extr, "rotation_xyzw", 4);
  if (!q.ok()) return q.status();
  const Eigen::Quaterniond quat((*q)[3], (*q)[0], (*q)[1], (*q)[2]);
  if (std::abs(quat.norm() - 1.0) > 1e-6) {
    return Status::Error(YamlWhere(file, extr["rotation_xyzw"], "T_cam_from_gpr.rotation_xyzw") +
                         ": not a unit quaternion");
  }
  rig.cam_from_gpr = Rigid3d(quat, Eigen::Vector3d((*t)[0], (*t)[1], (*t)[2]));

  return Status::Ok();
}

// `landmarks:` the catalogue of plates.
Status ReadCatalogue(const std::string& file, const YAML::Node& lm, LandmarkCatalogue* out) {
  LandmarkCatalogue& landmarks = *out;
  if (!lm || !lm.IsMap()) return Status::Error(file + ": landmarks: missing");
  TS_RETURN_IF_ERROR(
      CheckYamlKeys(file, lm, {"top_colors_rgb", "checker_cell_m", "dot_diameter_m", "plate_types"},
                    "landmarks"));
  const YAML::Node colors = lm["top_colors_rgb"];
  if (!colors || !colors.IsSequence() || colors.size() != 2) {
    return Status::Error(YamlWhere(file, lm, "landmarks.top_colors_rgb") +
                         ": expected two [r, g, b]");
  }
  for (size_t i = 0; i < 2; ++i) {
    if (!colors[i].IsSequence() || colors[i].size() != 3) {
      return Status::Error(YamlWhere(file, colors, "landmarks.top_colors_rgb") +
                           ": expected [r, g, b]");
    }
    try {
      for (size_t k = 0; k < 3; ++k) {
        const int v = colors[i][k].as<int>();
        if (v < 0 || v > 255) throw YAML::Exception(colors[i][k].Mark(), "out of range");
        landmarks.top_colors_rgb[i][k] = v;
      }
    } catch (const YAML::Exception&) {
      return Status::Error(YamlWhere(file, colors, "landmarks.top_colors_rgb") +
                           ": expected integers in [0, 255]");
    }
  }
  Expected<double> cell = YamlDouble(file, lm, "checker_cell_m");
  if (!cell.ok()) return cell.status();
  if (*cell <= 0.0 || *cell > 10.0)
    return Status::Error(YamlWhere(file, lm["checker_cell_m"], "landmarks.checker_cell_m") +
                         ": must be in (0, 10] m");
  landmarks.checker_cell_m = *cell;
  Expected<double> dot = YamlDouble(file, lm, "dot_diameter_m");
  if (!dot.ok()) return dot.status();
  if (*dot < 0.0 || *dot > *cell)
    return Status::Error(YamlWhere(file, lm["dot_diameter_m"], "landmarks.dot_diameter_m") +
                         ": must be in [0, checker_cell_m]");
  landmarks.dot_diameter_m = *dot;
  const YAML::Node types = lm["plate_types"];
  if (types && !types.IsSequence())
    return Status::Error(YamlWhere(file, types, "landmarks.plate_types") + ": expected a list");
  if (types && types.IsSequence()) {
    for (const YAML::Node& p : types) {
      TS_RETURN_IF_ERROR(CheckYamlKeys(file, p, {"length_m", "width_m"}, "landmarks.plate_types"));
      Expected<double> l = YamlDouble(file, p, "length_m");
      if (!l.ok()) return l.status();
      Expected<double> w = YamlDouble(file, p, "width_m");
      if (!w.ok()) return w.status();
      if (*l <= 0 || *w <= 0 || *l > 100 || *w > 100)
        return Status::Error(YamlWhere(file, p, "plate_types") + ": sizes must be in (0, 100] m");
      landmarks.plate_types.push_back({*l, *w});
    }
  }
  return Status::Ok();
}

}  // namespace

Expected<Rig> ReadRig(const std::filesystem::path& path) {
  const std::string file = path.string();
  Expected<YAML::Node> root = LoadYamlFile(file);
  if (!root.ok()) return root.status();
  Rig rig;
  TS_RETURN_IF_ERROR(CheckYamlKeys(file, *root, {"T_cam_from_gpr", "landmarks", "encoder", "gpr"}));
  if (const YAML::Node gpr = (*root)["gpr"]) {
    Expected<GprAntenna> antenna = ReadGprAntenna(file, gpr);
    if (!antenna.ok()) return antenna.status();
    rig.gpr_antenna = *antenna;
  }
  if (const YAML::Node enc = (*root)["encoder"])
    TS_RETURN_IF_ERROR(ReadEncoderSigmas(file, enc, &rig));
  TS_RETURN_IF_ERROR(ReadExtrinsics(file, (*root)["T_cam_from_gpr"], &rig));
  TS_RETURN_IF_ERROR(ReadCatalogue(file, (*root)["landmarks"], &rig.landmarks));
  return rig;
}

}  // namespace trisense::core
