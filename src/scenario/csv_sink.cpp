#include "apfc/scenario/csv_sink.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "apfc/scenario/run.hpp"

namespace apfc {

CsvSink::CsvSink(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  f_ = std::fopen(tmp_.c_str(), "w");
  if (f_ == nullptr)
    throw std::runtime_error(path_ + ": cannot write: " + std::string(std::strerror(errno)));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
}

CsvSink::~CsvSink() { discard(); }

void CsvSink::discard() {
  if (f_ == nullptr) return;
  std::fclose(f_);
  f_ = nullptr;
  std::remove(tmp_.c_str());
}

void CsvSink::begin(const std::vector<std::string>& columns) {
  ncols_ = columns.size();
  line_.assign(ncols_ * 24 + 2, '\0');
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += '\n';
  if (f_ && std::fwrite(header.data(), 1, header.size(), f_) != header.size()) failed_ = true;
}

void CsvSink::row(const double* v) {
  if (f_ == nullptr || failed_) return;
  char* p = line_.data();
  char* const end = line_.data() + line_.size();
  for (size_t c = 0; c < ncols_; ++c) {
    if (c) *p++ = ',';
    // as printf's %.12g
    const auto res = std::to_chars(p, end - 1, v[c], std::chars_format::general, 12);
    p = res.ptr;
  }
  *p++ = '\n';
  const size_t len = static_cast<size_t>(p - line_.data());
  if (std::fwrite(line_.data(), 1, len, f_) != len) failed_ = true;
}

void CsvSink::finish() {
  if (f_ == nullptr) throw std::runtime_error(path_ + ": already finished");
  const bool ok = !failed_ && std::ferror(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": write failed (disk full?)");
  }
  moveIntoPlace(tmp_, path_);
}

}  // namespace apfc
