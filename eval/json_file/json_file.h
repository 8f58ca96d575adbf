#pragma once
// A JSON file read whole: its object, or one line naming the file and what
// is wrong with it (missing, unreadable, not JSON).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/io/status.h"

namespace trisense::eval {

core::Expected<nlohmann::ordered_json> ReadJsonFile(const std::filesystem::path& path);

}  // namespace trisense::eval
