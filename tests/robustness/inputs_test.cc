// The bad-input catalogue: every input type a user hands the bench (scenario
// YAML, --set, calib.yaml, rig.yaml, frames.csv, DZT, TUM, PNG, an import
// folder) fed with empty and truncated files, wrong types, NaN and inf,
// negative and absurd sizes, missing images, duplicate or decreasing
// timestamps and unknown keys. Each must give one line on stderr naming the
// file, exit code 2, and no output folder that looks complete.
#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "core/io/file_util.h"
#include "tests/cli_runner.h"

namespace trisense {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;

const std::string kStraight = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";

// A small valid dataset, simulated once (PNG frames: the cases name them).
const fs::path& Base() {
  static const fs::path dir = [] {
    const fs::path d = testing::TempDir("robustness_base") / "run";
    const testing::CliResult r =
        RunCli("simulate " + kStraight + " --out " + d.string() +
               " --set camera.width_px=160 --set camera.height_px=120 --set camera.jpeg_quality=0");
    EXPECT_EQ(r.code, 0) << r.err;
    return d;
  }();
  return dir;
}

std::string Read(const fs::path& p) { return core::ReadTextFile(p).value(); }
void Write(const fs::path& p, const std::string& text) {
  ASSERT_TRUE(core::WriteTextFile(p, text).ok());
}
// Replaces the first `from` in a file.
void Replace(const fs::path& p, const std::string& from, const std::string& to) {
  std::string text = Read(p);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << p;
  text.replace(at, from.size(), to);
  Write(p, text);
}

// Sets cell (row, column) of a CSV file; row 0 is the first after the header.
void SetCell(const fs::path& p, int row, int column, const std::string& value) {
  std::vector<std::string> lines;
  std::istringstream in(Read(p));
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::vector<std::string> cells;
  std::istringstream cs(lines.at(row + 1));
  for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
  cells.at(column) = value;
  std::string joined, text;
  for (const std::string& c : cells) joined += (joined.empty() ? "" : ",") + c;
  lines[row + 1] = joined;
  for (const std::string& l : lines) text += l + "\n";
  Write(p, text);
}

// The value of cell (row, column).
std::string Cell(const fs::path& p, int row, int column) {
  std::istringstream in(Read(p));
  std::string l;
  for (int i = 0; i <= row + 1; ++i) std::getline(in, l);
  std::istringstream cs(l);
  std::string c;
  for (int i = 0; i <= column; ++i) std::getline(cs, c, ',');
  return c;
}

// Replaces the whole line that starts with `prefix`.
void ReplaceLine(const fs::path& p, const std::string& prefix, const std::string& line) {
  std::string text = Read(p);
  const size_t at = text.find("\n" + prefix);
  ASSERT_NE(at, std::string::npos) << prefix << " not in " << p;
  text.replace(at + 1, text.find('\n', at + 1) - at - 1, line);
  Write(p, text);
}

int cases = 0;

void ExpectRefused(const testing::CliResult& r, const std::string& names, const std::string& what) {
  ++cases;
  EXPECT_EQ(r.code, 2) << what << ": " << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos)
      << what << ": does not name " << names << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": not one line:\n"
                                                             << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << what << ": crashed";
}

struct DatasetCase {
  std::string what;
  std::string file;  // relative to dataset/, named in the error
  std::function<void(const fs::path& dataset)> spoil;
};

std::vector<DatasetCase> DatasetCases() {
  const auto set = [](const std::string& file, const std::string& text) {
    return [=](const fs::path& d) { Write(d / file, text); };
  };
  const auto cut = [](const std::string& file, double keep) {
    return [=](const fs::path& d) {
      const std::string t = Read(d / file);
      Write(d / file, t.substr(0, static_cast<size_t>(keep * t.size())));
    };
  };
  const auto replace = [](const std::string& file, const std::string& from, const std::string& to) {
    return [=](const fs::path& d) { Replace(d / file, from, to); };
  };
  const std::string calib = "camera/calib.yaml", frames = "camera/frames.csv", rig = "rig.yaml",
                    dzt = "gpr/line.dzt";
  return {
      {"calib.yaml empty", calib, set(calib, "")},
      {"calib.yaml truncated", calib, cut(calib, 0.5)},
      {"calib.yaml fx not a number", calib, replace(calib, "fx: ", "fx: wide")},
      {"calib.yaml fx NaN", calib, replace(calib, "fx: ", "fx: .nan #")},
      {"calib.yaml cx inf", calib, replace(calib, "cx: ", "cx: .inf #")},
      {"calib.yaml negative width", calib, replace(calib, "width: 160", "width: -160")},
      {"calib.yaml absurd width", calib, replace(calib, "width: 160", "width: 1000000000")},
      {"calib.yaml principal point outside", calib, replace(calib, "cy: ", "cy: 9999 #")},
      {"calib.yaml unknown key", calib, replace(calib, "width:", "skew: 0\nwidth:")},
      {"calib.yaml a list", calib, set(calib, "- 1\n- 2\n")},
      {"frames.csv empty", frames, set(frames, "")},
      {"frames.csv truncated mid-row", frames,
       [](const fs::path& d) {
         const std::string t = Read(d / "camera/frames.csv");
         size_t at = 0;
         for (int i = 0; i < 6; ++i) at = t.find('\n', at) + 1;
         Write(d / "camera/frames.csv", t.substr(0, t.find(',', at) + 1));  // "5,"
       }},
      {"frames.csv no column t_s", frames, replace(frames, "index,t_s,file", "index,time,file")},
      {"frames.csv t_s NaN", frames,
       [](const fs::path& d) { SetCell(d / "camera/frames.csv", 1, 1, "nan"); }},
      {"frames.csv t_s inf", frames,
       [](const fs::path& d) { SetCell(d / "camera/frames.csv", 3, 1, "inf"); }},
      {"frames.csv duplicate timestamp", frames,
       [](const fs::path& d) {
         const fs::path f = d / "camera/frames.csv";
         SetCell(f, 1, 1, Cell(f, 0, 1));
       }},
      {"frames.csv decreasing timestamp", frames,
       [](const fs::path& d) { SetCell(d / "camera/frames.csv", 2, 1, "0.1"); }},
      {"frames.csv decreasing index", frames,
       [](const fs::path& d) { SetCell(d / "camera/frames.csv", 1, 0, "0"); }},
      {"frames.csv negative index", frames,
       [](const fs::path& d) { SetCell(d / "camera/frames.csv", 0, 0, "-1"); }},
      {"frames.csv image outside camera/", frames,
       replace(frames, "images/000001.png", "../../x.png")},
      {"frames.csv header only", frames, set(frames, "index,t_s,file\n")},
      {"image missing", "images/000003.png",
       [](const fs::path& d) { fs::remove(d / "camera/images/000003.png"); }},
      {"image not a PNG", "images/000000.png", set("camera/images/000000.png", "not a png")},
      {"image of another size", "images/000000.png",
       [](const fs::path& d) {
         const std::string png = Read(d / "camera/images/000000.png");
         Write(d / "camera/images/000000.png", png);
         Replace(d / "camera/calib.yaml", "height: 120", "height: 100");
       }},
      {"rig.yaml empty", rig, set(rig, "")},
      {"rig.yaml truncated", rig, cut(rig, 0.3)},
      {"rig.yaml unknown top key", rig, replace(rig, "landmarks:", "lever_arm: 1\nlandmarks:")},
      {"rig.yaml unknown nested key", rig,
       replace(rig, "  translation_m:", "  scale: 1\n  translation_m:")},
      {"rig.yaml translation NaN", rig,
       [](const fs::path& d) {
         ReplaceLine(d / "rig.yaml", "  translation_m:", "  translation_m: [.nan, 0, 0.9]");
       }},
      {"rig.yaml translation a word", rig,
       [](const fs::path& d) {
         ReplaceLine(d / "rig.yaml", "  translation_m:", "  translation_m: [0, zero, 0.9]");
       }},
      {"rig.yaml rotation not unit", rig,
       [](const fs::path& d) {
         ReplaceLine(d / "rig.yaml", "  rotation_xyzw:", "  rotation_xyzw: [0, 0, 0, 3]");
       }},
      {"rig.yaml colour 300", rig,
       [](const fs::path& d) {
         ReplaceLine(d / "rig.yaml",
                     "  top_colors_rgb:", "  top_colors_rgb: [[300, 0, 0], [0, 0, 0]]");
       }},
      {"rig.yaml negative checker cell", rig,
       replace(rig, "checker_cell_m: ", "checker_cell_m: -")},
      {"line.dzt empty", dzt, set(dzt, "")},
      {"line.dzt truncated header", dzt, cut(dzt, 0.0001)},
      {"line.dzt bad tag", dzt,
       [](const fs::path& d) {
         std::string b = Read(d / "gpr/line.dzt");
         b[0] = 0x34;
         b[1] = 0x12;
         Write(d / "gpr/line.dzt", b);
       }},
      {"line.dzt one sample per scan declared", dzt,
       [](const fs::path& d) {
         std::string b = Read(d / "gpr/line.dzt");
         b[4] = 1;
         b[5] = 0;
         Write(d / "gpr/line.dzt", b);
       }},
      {"line.dzt data offset past the end", dzt,
       [](const fs::path& d) {
         std::string b = Read(d / "gpr/line.dzt").substr(0, 4096);
         b[2] = '\xff';
         b[3] = '\x7f';
         Write(d / "gpr/line.dzt", b);
       }},
      {"line.dzt missing", dzt, [](const fs::path& d) { fs::remove(d / "gpr/line.dzt"); }},
  };
}

TEST(Robustness, DatasetFilesFedToFuse) {
  const fs::path root = testing::TempDir("robustness_dataset");
  int n = 0;
  for (const DatasetCase& c : DatasetCases()) {
    const fs::path dir = root / std::to_string(n++);
    fs::create_directories(dir);
    fs::copy(Base() / "dataset", dir / "dataset", fs::copy_options::recursive);
    c.spoil(dir / "dataset");
    const fs::path name = fs::path(c.file).filename();
    ExpectRefused(RunCli("fuse " + (dir / "dataset").string() + " --out " + (dir / "out").string()),
                  name.string(), c.what);
    EXPECT_FALSE(fs::exists(dir / "out" / "fused")) << c.what;
    EXPECT_FALSE(fs::exists(dir / "out" / "fused.partial")) << c.what;
  }
}

TEST(Robustness, ImportFoldersFedToFuse) {
  const fs::path root = testing::TempDir("robustness_import");
  // A valid import: the truth's poses re-expressed in W = first camera.
  const std::string tum = Read(Base() / "truth" / "camera_poses.tum");
  const std::vector<std::pair<std::string, std::function<void(const fs::path&)>>> cases = {
      {"trajectory.tum empty", [](const fs::path& f) { Write(f / "trajectory.tum", ""); }},
      {"trajectory.tum seven columns",
       [](const fs::path& f) { Write(f / "trajectory.tum", "0.0 1 2 3 0 0 0\n"); }},
      {"trajectory.tum NaN",
       [](const fs::path& f) { Write(f / "trajectory.tum", "0.0 nan 0 0 0 0 0 1\n"); }},
      {"trajectory.tum not unit",
       [](const fs::path& f) { Write(f / "trajectory.tum", "0.0 0 0 0 0 0 0 2\n"); }},
      {"trajectory.tum decreasing",
       [](const fs::path& f) {
         Write(f / "trajectory.tum", "0.4 0 0 0 0 0 0 1\n0.2 0 0 0 0 0 0 1\n");
       }},
      {"trajectory.tum missing", [](const fs::path&) {}},
      {"points.csv NaN",
       [&](const fs::path& f) {
         Write(f / "trajectory.tum", tum);
         Write(f / "points.csv", "id,x,y,z\n1,0,nan,1\n");
       }},
      {"observations.csv unknown point",
       [&](const fs::path& f) {
         Write(f / "trajectory.tum", tum);
         Write(f / "points.csv", "id,x,y,z\n1,0,0,1\n");
         Write(f / "observations.csv", "frame,point,u_px,v_px\n0,7,10,10\n");
       }},
  };
  int n = 0;
  for (const auto& [what, make] : cases) {
    const fs::path dir = root / std::to_string(n++);
    fs::create_directories(dir / "import");
    make(dir / "import");
    const std::string file = what.substr(0, what.find(' '));
    ExpectRefused(RunCli("fuse " + (Base() / "dataset").string() + " --out " +
                         (dir / "out").string() + " --vo-import " + (dir / "import").string()),
                  file, what);
    EXPECT_FALSE(fs::exists(dir / "out" / "fused")) << what;
  }
}

TEST(Robustness, ScenariosAndOverrides) {
  const fs::path root = testing::TempDir("robustness_scenario");
  const std::string plates =
      "landmarks:\n  - {x_m: 2.0, y_m: 0.0, yaw_deg: 0.0, length_m: 0.3, width_m: 0.6}\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"empty", ""},
      {"truncated", "landmarks:\n  - {x_m: 2.0, y_m: 0.0, yaw_deg: 0.0, len"},
      {"wrong type", plates + "camera:\n  width_px: wide\n"},
      {"NaN", plates + "camera:\n  fps: .nan\n"},
      {"inf", plates + "encoder:\n  scale_error: .inf\n"},
      {"negative size", plates + "deck:\n  length_m: -4\n"},
      {"absurd size", plates + "camera:\n  width_px: 1000000000\n"},
      {"absurd samples", plates + "gpr:\n  samples: 1000000000\n"},
      {"unknown key", plates + "camera:\n  fsp: 5\n"},
      {"a list", "- 1\n"},
      {"binary", std::string("\x89PNG\r\n\x1a\n\0\0", 10)},
  };
  int n = 0;
  for (const auto& [what, text] : files) {
    const fs::path dir = root / std::to_string(n++);
    fs::create_directories(dir);
    Write(dir / "s.yaml", text);
    ExpectRefused(
        RunCli("simulate " + (dir / "s.yaml").string() + " --out " + (dir / "out").string()),
        (dir / "s.yaml").string(), what);
    EXPECT_FALSE(fs::exists(dir / "out" / "dataset")) << what;
  }
  for (const std::string set : {"camera.fps=.nan", "camera.width_px=-5", "gpr.samples=1e12",
                                "deck.eps_r=inf", "landmarks.7.x_m=1", "camera=3", "seed=0.5"}) {
    const fs::path dir = root / std::to_string(n++);
    ExpectRefused(RunCli("run --out " + dir.string() + " --set " + set), "--set " + set, set);
    EXPECT_FALSE(fs::exists(dir / "dataset")) << set;
  }
}

TEST(Robustness, DztFilesFedToRadargram) {
  const fs::path root = testing::TempDir("robustness_dzt");
  const std::string good = Read(Base() / "dataset/gpr/line.dzt");
  const std::vector<std::pair<std::string, std::string>> files = {
      {"empty", ""},
      {"truncated header", good.substr(0, 700)},
      {"header only, less than a scan", good.substr(0, 1024 + 100)},
      {"text", "this is not a radargram\n"},
  };
  int n = 0;
  for (const auto& [what, bytes] : files) {
    const fs::path file = root / (std::to_string(n++) + ".dzt");
    Write(file, bytes);
    ExpectRefused(RunCli("radargram " + file.string() + " --out " + (root / "x.png").string()),
                  file.string(), what);
  }
  EXPECT_FALSE(fs::exists(root / "x.png"));
}

TEST(Robustness, CatalogueSize) {
  // Runs last (gtest keeps declaration order): every case above was counted.
  RecordProperty("cases", cases);
  std::printf("bad-input catalogue: %d cases, all exit 2 with one line\n", cases);
  EXPECT_GE(cases, 60);
}

}  // namespace
}  // namespace trisense
