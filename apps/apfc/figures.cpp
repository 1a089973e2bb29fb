#include "figures.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "data_dir.hpp"

namespace apfc::cli {

namespace {

// Runs argv[0] (PATH searched) with the arguments, output to this process's stdout/stderr
// (quiet: to /dev/null), and waits. The child dies with this process (PR_SET_PDEATHSIG): a
// killed run leaves no figure process behind. Returns the exit status (-1: could not start,
// 128 + signal if killed).
int runProcess(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent is already gone
    if (quiet) {
      if (FILE* null = std::fopen("/dev/null", "w")) {
        dup2(fileno(null), STDOUT_FILENO);
        dup2(fileno(null), STDERR_FILENO);
      }
    }
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

bool hasMatplotlib(const std::string& python) {
  return runProcess({python, "-c", "import matplotlib"}, true) == 0;
}

std::string commandText(const std::vector<std::string>& args) {
  std::string out;
  for (const auto& a : args) out += (out.empty() ? "" : " ") + a;
  return out;
}

const char* kNoPython =
    "no Python interpreter with matplotlib found (tried $APFC_PYTHON, /usr/bin/python3, "
    "python3); install Debian's python3-matplotlib or pass --no-figures";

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
  return runFigureScript("figures.py", {run_dir, "--out", out_dir});
}

std::string runFigureScript(const std::string& name, const std::vector<std::string>& args) {
  const std::string python = findPythonWithMatplotlib();
  if (python.empty()) return kNoPython;
  const std::string script = findDataFile(name);
  if (script.empty()) return name + " not found (looked in " + dataDirsText() + ")";
  std::vector<std::string> cmd{python, script};
  cmd.insert(cmd.end(), args.begin(), args.end());
  const int status = runProcess(cmd, false);
  if (status != 0)
    return "figure script failed (exit status " + std::to_string(status) + "): " + commandText(cmd);
  return "";
}

}  // namespace apfc::cli
