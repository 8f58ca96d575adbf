#include "core/io/content_hash.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/io/camera_dataset.h"

namespace trisense::core {

namespace fs = std::filesystem;

namespace {

// SplitMix64's finaliser: every input bit reaches every output bit.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Hasher {
 public:
  void Add(const char* data, size_t n) {
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, data + i, 8);
      h_ = Mix(h_ ^ w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, data + i, n - i);
    h_ = Mix(h_ ^ tail ^ (static_cast<std::uint64_t>(n) << 56));
  }
  void Add(const std::string& s) { Add(s.data(), s.size()); }
  std::string Hex() const {
    char buf[24];
    std::snprintf(buf, sizeof(buf), "h64:%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 0x74726973656e7365ULL;  // "trisense"
};

// The file's name and bytes (and their count) into `h`.
Status AddFile(Hasher& h, const fs::path& root, const std::string& name,
               std::vector<char>& buffer) {
  std::ifstream in(root / name, std::ios::binary);
  if (!in) return Status::Error((root / name).string() + ": cannot open");
  h.Add(name);
  size_t size = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const size_t got = static_cast<size_t>(in.gcount());
    h.Add(buffer.data(), got);
    size += got;
  }
  h.Add(std::to_string(size));
  return Status::Ok();
}

}  // namespace

std::string HashText(const std::string& text) {
  Hasher h;
  h.Add(text);
  return h.Hex();
}

Expected<std::string> HashFiles(const fs::path& root, const std::vector<std::string>& files) {
  Hasher h;
  std::vector<char> buffer(1 << 20);
  for (const std::string& name : files) TS_RETURN_IF_ERROR(AddFile(h, root, name, buffer));
  return h.Hex();
}

Expected<std::string> DatasetHash(const fs::path& dataset, const HeldImages* held) {
  Expected<std::vector<FrameRecord>> frames = ReadFrames(dataset / "camera" / "frames.csv");
  if (!frames.ok()) return frames.status();
  Hasher h;
  std::vector<char> buffer(1 << 20);
  for (const char* name : {"camera/calib.yaml", "camera/frames.csv", "gpr/line.dzt", "rig.yaml"})
    TS_RETURN_IF_ERROR(AddFile(h, dataset, name, buffer));
  for (const FrameRecord& f : *frames) {
    const std::string name = "camera/" + f.file;
    const ImageRgb8* image = held ? held->Find(f.file) : nullptr;
    if (!image) {
      TS_RETURN_IF_ERROR(AddFile(h, dataset, name, buffer));
      continue;
    }
    h.Add(name + " held " + std::to_string(image->width) + "x" + std::to_string(image->height));
    h.Add(reinterpret_cast<const char*>(image->data.data()), image->data.size());
  }
  return h.Hex();
}

Expected<std::string> FolderHash(const fs::path& folder) {
  std::error_code ec;
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    if (e.is_regular_file()) files.push_back(e.path().filename().string());
  }
  if (ec) return Status::Error(folder.string() + ": cannot list: " + ec.message());
  std::sort(files.begin(), files.end());
  return HashFiles(folder, files);
}

}  // namespace trisense::core
