// A run's time series: named columns, one row per output instant, kept in one flat buffer and/or
// passed on to a LogSink as it is appended (a long run streams its rows instead of keeping them).
#pragma once

#include <string>
#include <vector>

#include "apfc/sim/log_sink.hpp"

namespace apfc {

class TrajectoryLog {
 public:
  TrajectoryLog() = default;
  explicit TrajectoryLog(std::vector<std::string> columns) : cols_(std::move(columns)) {}

  const std::vector<std::string>& columns() const { return cols_; }
  int numColumns() const { return static_cast<int>(cols_.size()); }
  // Rows appended (kept or not).
  long numRows() const { return rows_; }
  // Rows held in memory: numRows() when keeping, else 0.
  long numKeptRows() const {
    return cols_.empty() ? 0 : static_cast<long>(data_.size() / cols_.size());
  }
  bool keepsRows() const { return keep_; }
  // From now on each appended row also goes to sink (null: none; begin() is called here), and is
  // kept in memory only if keep_rows.
  void attach(LogSink* sink, bool keep_rows) {
    sink_ = sink;
    keep_ = keep_rows;
    if (sink_) sink_->begin(cols_);
  }
  void reserve(long rows) {
    if (keep_) data_.reserve(static_cast<size_t>(rows) * cols_.size());
  }
  // Appends one row of numColumns() values.
  void append(const double* row) {
    if (keep_) data_.insert(data_.end(), row, row + cols_.size());
    if (sink_) sink_->row(row);
    ++rows_;
  }
  double at(long row, int col) const {
    return data_[static_cast<size_t>(row) * cols_.size() + col];
  }
  // The values, row after row (numRows() x numColumns(), row-major); stable until the next append.
  const double* data() const { return data_.data(); }
  // Index of a column, -1 if absent.
  int column(const std::string& name) const;
  // All values of one column.
  std::vector<double> series(const std::string& name) const;

 private:
  std::vector<std::string> cols_;
  std::vector<double> data_;
  long rows_ = 0;
  bool keep_ = true;
  LogSink* sink_ = nullptr;
};

// "a_1".."a_n" column names.
std::vector<std::string> indexedNames(const std::string& base, int n);

}  // namespace apfc
