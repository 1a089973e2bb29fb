// A run's time series: named columns, one row per output instant, kept in one flat buffer.
#pragma once

#include <string>
#include <vector>

namespace apfc {

class TrajectoryLog {
 public:
  TrajectoryLog() = default;
  explicit TrajectoryLog(std::vector<std::string> columns) : cols_(std::move(columns)) {}

  const std::vector<std::string>& columns() const { return cols_; }
  int numColumns() const { return static_cast<int>(cols_.size()); }
  long numRows() const {
    return cols_.empty() ? 0 : static_cast<long>(data_.size() / cols_.size());
  }
  void reserve(long rows) { data_.reserve(static_cast<size_t>(rows) * cols_.size()); }
  // Appends one row of numColumns() values.
  void append(const double* row) { data_.insert(data_.end(), row, row + cols_.size()); }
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
};

// "a_1".."a_n" column names.
std::vector<std::string> indexedNames(const std::string& base, int n);

}  // namespace apfc
