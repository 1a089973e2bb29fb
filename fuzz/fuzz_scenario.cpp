// libFuzzer target: the scenario loader with --set overrides. An input is a scenario file, then
// optionally a line "%%" followed by one override KEY=VALUE per line. The file is written to
// DIR/scenarios/fuzz.yaml with DIR/models the source tree's models (the relative paths of the
// seed scenarios resolve). Every input must load or throw; a crash or sanitizer report is a
// finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apfc/scenario/scenario.hpp"

namespace {

std::string scenarioPath() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("apfc-fuzz-" + std::to_string(getpid()));
  fs::create_directories(dir / "scenarios");
  std::error_code ec;
  fs::create_directory_symlink(fs::path(APFC_SOURCE_DIR) / "models", dir / "models", ec);
  return (dir / "scenarios" / "fuzz.yaml").string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = scenarioPath();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string yaml = text;
  std::vector<std::string> sets;
  const std::size_t split = text.find("\n%%\n");
  if (split != std::string::npos) {
    yaml = text.substr(0, split + 1);
    std::size_t at = split + 4;
    while (at < text.size()) {
      std::size_t end = text.find('\n', at);
      if (end == std::string::npos) end = text.size();
      sets.push_back(text.substr(at, end - at));
      at = end + 1;
    }
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << yaml;
  try {
    (void)apfc::loadScenario(path, sets);
  } catch (const std::exception&) {
  }
  return 0;
}
