// A run's log streamed to a CSV file as it is made (header line, then one row per output
// instant, 12 significant digits): the rows are never all in memory. Written to PATH.tmp and
// renamed to PATH by finish(), so PATH is never half-written; dropped without finish(), the
// temporary file is removed.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "apfc/sim/log_sink.hpp"

namespace apfc {

class CsvSink : public LogSink {
 public:
  // Opens PATH.tmp for writing; throws std::runtime_error if it cannot.
  explicit CsvSink(std::string path);
  ~CsvSink() override;
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;

  void begin(const std::vector<std::string>& columns) override;
  void row(const double* values) override;
  // Flushes, closes and renames to PATH; throws std::runtime_error on any write error so far.
  void finish();
  const std::string& path() const { return path_; }

 private:
  void discard();
  std::string path_, tmp_;
  FILE* f_ = nullptr;
  size_t ncols_ = 0;
  bool failed_ = false;
  std::vector<char> line_;
};

}  // namespace apfc
