#include "data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace apfc::cli {

namespace fs = std::filesystem;

std::vector<std::string> dataDirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("APFC_DATA_DIR"); env != nullptr && *env != '\0')
    dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / APFC_DATA_FROM_BIN).lexically_normal().string());
  dirs.emplace_back(APFC_SCRIPTS_SOURCE_DIR);
  dirs.emplace_back(APFC_PROJECT_SOURCE_DIR);
  return dirs;
}

std::string findDataFile(const std::string& rel) {
  for (const auto& d : dataDirs()) {
    std::error_code ec;
    const fs::path p = fs::path(d) / rel;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return "";
}

std::string dataDirsText() {
  const auto dirs = dataDirs();
  std::string out;
  for (size_t i = 0; i < dirs.size(); ++i)
    out += (i == 0 ? "" : i + 1 == dirs.size() ? " and " : ", ") + dirs[i];
  return out;
}

}  // namespace apfc::cli
