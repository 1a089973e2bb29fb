// Parameter studies: each a named list of cases, a case being a set of scenario overrides run on
// one base scenario. The studies (kf, taylor, mismatch, noise, rate, disturbance, eps) are declared
// here once; the runner (case_runner.hpp) and the tables (collect.hpp) are generic.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace apfc::study {

// Bad study input (unknown study or controller, bad shard); what() is the one-line message.
class StudyError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct StudyCase {
  std::string id;  // its directory name, unique in the study ([A-Za-z0-9_.+-])
  std::vector<std::pair<std::string, std::string>> params;  // table columns: name -> value
  std::vector<std::string> overrides;  // KEY=VALUE, applied after the user's --set entries
};

// A metric column of the table: a key of summary.json's "metrics", a header and its unit.
struct MetricColumn {
  std::string key;
  std::string header;
};

// The study's key relation as a figure: y metrics (one panel each) against parameter x, one
// line (or bar group) per value of parameter series.
struct FigureSpec {
  std::string x, series;
  std::vector<std::string> y;
  bool logx = false, logy = true;
  bool categorical = false;  // x is a label (bars), not a number
};

struct Study {
  std::string name, title;
  std::string question;             // what it tests, one paragraph (for study.md)
  std::vector<std::string> params;  // parameter names, in column order
  std::vector<StudyCase> cases;
  std::vector<MetricColumn> metrics;
  FigureSpec figure;
};

// The study names, in reference order.
const std::vector<std::string>& studyNames();
// "a, b, c".
std::string studyNameList();
// The study NAME over the given controllers (registry names; empty: the study's default set).
// Throws StudyError on an unknown study or controller.
Study makeStudy(const std::string& name, const std::vector<std::string>& controllers = {});

// A shard "K/N" (1 <= K <= N): this process runs the cases i (0-based) with i % N == K - 1.
struct Shard {
  int k = 1, n = 1;
  bool contains(std::size_t i) const {
    return static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1;
  }
};
// Parses "K/N". Throws StudyError with a one-line message.
Shard parseShard(const std::string& text);

}  // namespace apfc::study
