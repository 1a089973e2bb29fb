#include "apfc/study/case_runner.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "apfc/scenario/run.hpp"

namespace apfc::study {

std::vector<std::string> caseOverrides(const CaseRunOptions& opt, const StudyCase& c) {
  std::vector<std::string> o = opt.sets;
  o.insert(o.end(), c.overrides.begin(), c.overrides.end());
  return o;
}

std::vector<std::unique_ptr<Scenario>> loadCases(const CaseRunOptions& opt,
                                                 const std::vector<StudyCase>& cases) {
  std::vector<std::unique_ptr<Scenario>> out;
  out.reserve(cases.size());
  for (const auto& c : cases) {
    try {
      out.push_back(loadScenario(opt.base, caseOverrides(opt, c)));
    } catch (const ScenarioError& e) {
      throw ScenarioError("case " + c.id + ": " + e.what());
    }
  }
  return out;
}

int runCases(const std::vector<std::unique_ptr<Scenario>>& scenarios,
             const std::vector<std::string>& dirs, const CaseRunOptions& opt) {
  if (scenarios.size() != dirs.size()) throw std::invalid_argument("runCases: one dir per case");
  const int total = static_cast<int>(scenarios.size());
  std::atomic<int> next{0};
  std::atomic<int> failed{0};
  std::mutex mu;  // guards done, error and the progress callback
  int done = 0;
  std::string error;

  // each worker takes the next case; a case touches only its own Scenario and directory
  auto worker = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= total) return;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (!error.empty()) return;
      }
      const auto& sc = *scenarios[static_cast<size_t>(i)];
      const std::filesystem::path dir(dirs[static_cast<size_t>(i)]);
      try {
        std::filesystem::create_directories(dir);
        std::error_code ec;
        std::filesystem::remove(dir / "summary.json", ec);
        std::filesystem::remove(dir / "trajectory.csv", ec);
        RunOutput run = runScenario(sc);
        if (!run.result.ok()) ++failed;
        if (opt.write_csv && run.result.ok())
          writeCsv(run.result.log, (dir / "trajectory.csv").string());
        writeFileAtomically((dir / "summary.json").string(), run.summary.dump(2) + "\n");
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (error.empty()) error = dir.string() + ": " + e.what();
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (opt.progress) opt.progress(done, total);
    }
  };
  const int jobs = std::max(1, std::min(opt.jobs, total));
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  return failed.load();
}

}  // namespace apfc::study
