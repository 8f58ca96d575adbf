#pragma once
// Content hashes that tie results to their inputs: fusion.json and
// metrics.json record the hash of the dataset they came from (and the
// truth's), so a fused/ folder is never scored against another survey's
// truth. Not cryptographic: a fast 64-bit mix of names and bytes.

#include <filesystem>
#include <string>
#include <vector>

#include "core/io/held_images.h"
#include "core/io/status.h"

namespace trisense::core {

// "h64:<16 hex digits>" over each file's path (relative to `root`, as given)
// and its bytes, in the order given. A missing file is an error.
Expected<std::string> HashFiles(const std::filesystem::path& root,
                                const std::vector<std::string>& files);

// "h64:<16 hex digits>" over `text`'s bytes.
std::string HashText(const std::string& text);

// The identity of a dataset folder (DESIGN.md section 3): calib.yaml,
// frames.csv, every image frames.csv names, the DZT and rig.yaml. An image
// in `held` counts by its pixels instead of its PNG file (which need not
// exist): the same images give another hash held than written.
Expected<std::string> DatasetHash(const std::filesystem::path& dataset,
                                  const HeldImages* held = nullptr);

// The identity of a truth folder: every regular file in it, by name.
Expected<std::string> FolderHash(const std::filesystem::path& folder);

}  // namespace trisense::core
