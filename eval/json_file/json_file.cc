#include "eval/json_file/json_file.h"

#include "core/io/file_util.h"

namespace trisense::eval {

core::Expected<nlohmann::ordered_json> ReadJsonFile(const std::filesystem::path& path) {
  core::Expected<std::string> text = core::ReadTextFile(path);
  if (!text.ok()) return text.status();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(*text, nullptr, false);
  if (j.is_discarded()) return core::Status::Error(path.string() + ": not JSON");
  return j;
}

}  // namespace trisense::eval
