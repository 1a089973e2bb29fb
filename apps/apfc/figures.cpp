#include "figures.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace apfc::cli {

namespace {

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

bool hasMatplotlib(const std::string& python) {
  const std::string cmd = quote(python) + " -c 'import matplotlib' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

std::string figureScript() {
  for (const char* p : {APFC_FIGURES_SOURCE, APFC_FIGURES_INSTALLED})
    if (std::filesystem::exists(p)) return p;
  return "";
}

}  // namespace

std::string findPythonWithMatplotlib() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("APFC_PYTHON")) candidates.emplace_back(env);
  candidates.emplace_back("/usr/bin/python3");
  candidates.emplace_back("python3");
  for (const auto& c : candidates)
    if (hasMatplotlib(c)) return c;
  return "";
}

std::string drawFigures(const std::string& run_dir, const std::string& out_dir) {
  const std::string python = findPythonWithMatplotlib();
  if (python.empty())
    return "no Python interpreter with matplotlib found (tried $APFC_PYTHON, /usr/bin/python3, "
           "python3); install Debian's python3-matplotlib or pass --no-figures";
  const std::string script = figureScript();
  if (script.empty())
    return "figures.py not found (looked in " APFC_FIGURES_SOURCE " and " APFC_FIGURES_INSTALLED
           ")";
  const std::string cmd =
      quote(python) + " " + quote(script) + " " + quote(run_dir) + " --out " + quote(out_dir);
  if (std::system(cmd.c_str()) != 0) return "figure script failed: " + cmd;
  return "";
}

std::string runFigureScript(const std::string& name, const std::vector<std::string>& args) {
  const std::string python = findPythonWithMatplotlib();
  if (python.empty())
    return "no Python interpreter with matplotlib found (tried $APFC_PYTHON, /usr/bin/python3, "
           "python3); install Debian's python3-matplotlib or pass --no-figures";
  std::string script;
  for (const std::string dir : {APFC_SCRIPTS_SOURCE_DIR, APFC_SCRIPTS_INSTALLED_DIR})
    if (std::filesystem::exists(dir + "/" + name)) {
      script = dir + "/" + name;
      break;
    }
  if (script.empty())
    return name + " not found (looked in " APFC_SCRIPTS_SOURCE_DIR
                  " and " APFC_SCRIPTS_INSTALLED_DIR ")";
  std::string cmd = quote(python) + " " + quote(script);
  for (const auto& a : args) cmd += " " + quote(a);
  if (std::system(cmd.c_str()) != 0) return "figure script failed: " + cmd;
  return "";
}

}  // namespace apfc::cli
