#pragma once
// Files that are either complete or absent: text files are written to a
// temporary name and renamed; whole output folders are built under a staging
// name and renamed when done, so nothing half-written looks complete.

#include <filesystem>
#include <string>

#include "core/io/status.h"

namespace trisense::core {

// Writes `content` to `path` through a temporary file and a rename.
Status WriteTextFile(const std::filesystem::path& path, const std::string& content);

// Reads a whole file; the error names the file.
Expected<std::string> ReadTextFile(const std::filesystem::path& path);

// A folder built under "<final>.partial" and renamed to <final> by Commit().
// If the StagedDir is destroyed without Commit(), the partial folder is removed.
class StagedDir {
 public:
  static Expected<StagedDir> Create(const std::filesystem::path& final_path);
  StagedDir(StagedDir&& other) noexcept;
  StagedDir& operator=(StagedDir&&) = delete;
  StagedDir(const StagedDir&) = delete;
  ~StagedDir();

  const std::filesystem::path& path() const { return staging_; }
  // Replaces any existing <final> folder with the staged one.
  Status Commit();

 private:
  StagedDir(std::filesystem::path final_path, std::filesystem::path staging);
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool active_ = true;
};

}  // namespace trisense::core
