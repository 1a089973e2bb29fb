// The generic typed reader of a scenario file (private to src/scenario): values by dotted path,
// defaults and ranges from the key table (keys.hpp), and every error as one line
// "FILE:LINE: KEY: what was expected" (or "FILE: --set KEY=VALUE: KEY: ..." for an override).
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "apfc/core/types.hpp"
#include "apfc/scenario/keys.hpp"

namespace apfc::scenario {

class Reader {
 public:
  // overrides: path -> the "--set" text that set it.
  Reader(std::string file, YAML::Node root, nlohmann::json& values,
         std::map<std::string, std::string> overrides);

  const std::string& file() const { return file_; }

  // Throws ScenarioError for the key at path (folds a multi-line what into one line).
  [[noreturn]] void fail(const std::string& path, const std::string& what) const;
  // Every (path, what) at once: one line each.
  [[noreturn]] void failAll(const std::vector<std::pair<std::string, std::string>>& bad) const;
  // The one-line message of fail(), without throwing.
  std::string message(const std::string& path, const std::string& what) const;

  // Unknown keys, duplicate keys (naming both lines) and empty values, over the whole tree.
  void checkTree() const;

  // The node at path, or an undefined node; has(): present in the file or the overrides.
  YAML::Node node(const std::string& path) const;
  bool has(const std::string& path) const;
  // 1-based line of the key at path, or of its nearest present parent; 0 if none.
  int lineOf(const std::string& path) const;
  // The value in the file, else the table's default (a missing required key fails).
  YAML::Node valueOrDefault(const std::string& path) const;

  // A finite number in the table's range (recorded).
  double number(const std::string& path) const;
  // A finite number whose range the component's validate() checks (recorded).
  double unchecked(const std::string& path) const;
  double toNumber(const std::string& path, const YAML::Node& n) const;
  // An integer in the table's range (checked false: the component's validate() checks it).
  long integer(const std::string& path, bool checked = true) const;
  bool boolean(const std::string& path) const;
  std::string choice(const std::string& path, const std::vector<std::string>& allowed) const;
  // A string; fallback when absent (the table's default if fallback is null).
  std::string string(const std::string& path, const char* fallback = nullptr) const;
  // size numbers (size < 0: any length >= 1).
  Vector vector(const std::string& path, int size) const;
  Vector toVector(const std::string& path, const YAML::Node& n, int size) const;
  // rows x cols from a scalar (s I), a list (diagonal) or a list of rows; the given size is
  // checked before anything is allocated.
  Matrix matrix(const std::string& path, int rows, int cols) const;

  template <typename T>
  void record(const std::string& path, const T& v) const {
    values_[nlohmann::json::json_pointer("/" + pointer(path))] = v;
  }
  void recordVector(const std::string& path, const Vector& v) const;

 private:
  static std::string pointer(std::string s);
  void walk(const YAML::Node& n, const std::string& prefix) const;

  std::string file_;
  YAML::Node root_;
  nlohmann::json& values_;
  std::map<std::string, std::string> overrides_;
};

// Applies "a.b.c=value" on the tree of file; returns the path. Throws ScenarioError
// "FILE: --set a.b.c=value: a.b.c: what".
std::string applyOverride(YAML::Node root, const std::string& file, const std::string& ov);

// "a, b, c".
std::string join(const std::vector<std::string>& v);
// A number as the messages print it.
std::string fmt(double v);

}  // namespace apfc::scenario
