#include "core/io/file_util.h"

#include <unistd.h>
#include <fstream>
#include <sstream>
#include <system_error>

namespace trisense::core {

namespace fs = std::filesystem;

Status WriteTextFile(const fs::path& path, const std::string& content) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec)
    return Status::Error(path.parent_path().string() + ": cannot create folder: " + ec.message());
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error(path.string() + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return Status::Error(path.string() + ": write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Status::Error(path.string() + ": cannot rename into place: " + ec.message());
  }
  return Status::Ok();
}

Expected<std::string> ReadTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path.string() + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Error(path.string() + ": read failed");
  return ss.str();
}

StagedDir::StagedDir(fs::path final_path, fs::path staging)
    : final_(std::move(final_path)), staging_(std::move(staging)) {}

StagedDir::StagedDir(StagedDir&& other) noexcept
    : final_(std::move(other.final_)), staging_(std::move(other.staging_)), active_(other.active_) {
  other.active_ = false;
}

Expected<StagedDir> StagedDir::Create(const fs::path& final_path) {
  const fs::path staging = final_path.string() + ".partial";
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec) return Status::Error(staging.string() + ": cannot create folder: " + ec.message());
  return StagedDir(final_path, staging);
}

StagedDir::~StagedDir() {
  if (!active_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

Status StagedDir::Commit() {
  TS_CHECK(active_) << "Commit() twice";
  std::error_code ec;
  fs::remove_all(final_, ec);
  if (ec) return Status::Error(final_.string() + ": cannot replace: " + ec.message());
  fs::rename(staging_, final_, ec);
  if (ec) return Status::Error(final_.string() + ": cannot rename into place: " + ec.message());
  active_ = false;
  return Status::Ok();
}

}  // namespace trisense::core
