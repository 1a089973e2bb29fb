// Where a run's log rows go as they are made, beside (or instead of) the in-memory TrajectoryLog:
// a CSV file streamed to disk (apfc run), the metrics accumulated on the fly, or both (TeeSink).
// Called from the simulation loop, outside the controller's real-time code.
#pragma once

#include <string>
#include <vector>

namespace apfc {

class LogSink {
 public:
  virtual ~LogSink() = default;
  // The column names, once, before the first row.
  virtual void begin(const std::vector<std::string>& columns) = 0;
  // One row of columns.size() values.
  virtual void row(const double* values) = 0;
};

// Forwards to two sinks (either may be null).
class TeeSink : public LogSink {
 public:
  TeeSink(LogSink* a, LogSink* b) : a_(a), b_(b) {}
  void begin(const std::vector<std::string>& columns) override {
    if (a_) a_->begin(columns);
    if (b_) b_->begin(columns);
  }
  void row(const double* values) override {
    if (a_) a_->row(values);
    if (b_) b_->row(values);
  }

 private:
  LogSink* a_;
  LogSink* b_;
};

}  // namespace apfc
