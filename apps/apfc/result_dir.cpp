#include "result_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

namespace apfc::cli {

namespace fs = std::filesystem;

namespace {

// DIR/.partial-PID of a process that is gone (kill(pid, 0) fails with ESRCH).
bool isStaleStage(const fs::path& p) {
  const std::string name = p.filename().string();
  const std::string prefix = ".partial-";
  if (name.rfind(prefix, 0) != 0) return false;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  if (pid == getpid()) return true;
  return kill(pid, 0) != 0 && errno == ESRCH;
}

// A result path that may be replaced: absent, or a regular file or a symlink.
bool replaceable(const fs::path& p) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(p, ec);
  if (ec || st.type() == fs::file_type::not_found) return true;
  return st.type() == fs::file_type::regular || st.type() == fs::file_type::symlink;
}

std::string what(const fs::path& p, const std::string& why) { return p.string() + ": " + why; }

}  // namespace

const std::vector<std::string>& resultFileNames() {
  static const std::vector<std::string> names{"trajectory.csv",   "summary.json",
                                              "fig3.png",         "fig4.png",
                                              "fig5.png",         "fig6.png",
                                              "fig7.png",         "fig8.png",
                                              "fig_compare.png",  "fig_mujoco_force.png",
                                              "report.html",      "tool_path.csv",
                                              "fig_tool_path.png"};
  return names;
}

ResultDir::ResultDir(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) {
    error_ = what(dir_, "cannot create the output directory: " + ec.message());
    return;
  }
  if (!fs::is_directory(dir_, ec)) {
    error_ = what(dir_, "is not a directory");
    return;
  }
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e2;
    if (it->is_directory(e2) && isStaleStage(it->path())) fs::remove_all(it->path(), e2);
  }
  const fs::path stage = fs::path(dir_) / (".partial-" + std::to_string(getpid()));
  if (!fs::create_directory(stage, ec) || ec) {
    error_ = what(dir_, "cannot write into the output directory: " +
                            (ec ? ec.message() : std::string("stage exists")));
    return;
  }
  stage_ = stage.string();
}

ResultDir::~ResultDir() {
  if (stage_.empty()) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
}

std::string ResultDir::stage(const std::string& file) const {
  return file.empty() ? stage_ : (fs::path(stage_) / file).string();
}

std::string ResultDir::commit() {
  const fs::path dir(dir_), stage(stage_);
  std::error_code ec;
  // check every target before moving anything
  std::vector<fs::path> staged;
  for (fs::directory_iterator it(stage, ec), end; !ec && it != end; it.increment(ec))
    staged.push_back(it->path());
  if (ec) return what(stage, ec.message());
  for (const auto& name : resultFileNames())
    if (!replaceable(dir / name))
      return what(dir / name,
                  "exists and is not a regular file (a directory?); not replaced, "
                  "results not written");
  const fs::path compare = dir / "compare";
  const bool have_compare = fs::exists(stage / "compare", ec);
  if (have_compare || fs::exists(compare, ec)) {
    if (fs::exists(compare, ec) && !fs::is_directory(compare, ec))
      return what(compare, "exists and is not a directory; not replaced, results not written");
    for (const char* f : {"trajectory.csv", "summary.json"})
      if (!replaceable(compare / f))
        return what(compare / f,
                    "exists and is not a regular file; not replaced, results not "
                    "written");
  }
  // stale results of an earlier run: removed (regular files only)
  for (const auto& name : resultFileNames())
    if (!fs::exists(stage / name, ec)) fs::remove(dir / name, ec);
  for (const char* f : {"trajectory.csv", "summary.json"})
    if (!have_compare) fs::remove(compare / f, ec);
  if (!have_compare) fs::remove(compare, ec);  // only if now empty
  for (const auto& p : staged) {
    const fs::path target = dir / p.filename();
    if (p.filename() == "compare") {
      fs::create_directories(target, ec);
      for (const char* f : {"trajectory.csv", "summary.json"})
        if (fs::exists(p / f)) fs::rename(p / f, target / f, ec);
    } else {
      fs::rename(p, target, ec);
    }
    if (ec) return what(target, "cannot write: " + ec.message());
  }
  return "";
}

}  // namespace apfc::cli
