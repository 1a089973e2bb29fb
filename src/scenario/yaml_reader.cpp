#include "yaml_reader.hpp"

#include <functional>
#include <sstream>

#include "apfc/scenario/scenario.hpp"

namespace apfc::scenario {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

namespace {

// One line: newlines (MuJoCo's and urdfdom's messages have them) become "; ".
std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r') {
      while (!out.empty() && out.back() == ' ') out.pop_back();
      if (!out.empty() && out.back() != ':' && out.back() != ';') out += ';';
      out += ' ';
    } else if (!(c == ' ' && !out.empty() && out.back() == ' ')) {
      out += c;
    }
  }
  return out;
}

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

}  // namespace

Reader::Reader(std::string file, YAML::Node root, nlohmann::json& values,
               std::map<std::string, std::string> overrides)
    : file_(std::move(file)),
      root_(std::move(root)),
      values_(values),
      overrides_(std::move(overrides)) {}

std::string Reader::message(const std::string& path, const std::string& what) const {
  // a key set (or one of whose parts was set) by --set is reported as that override
  for (const auto& [key, text] : overrides_)
    if (key == path || key.rfind(path + ".", 0) == 0 || path.rfind(key + ".", 0) == 0)
      return file_ + ": --set " + text + ": " + path + ": " + oneLine(what);
  std::ostringstream os;
  os << file_;
  const int line = lineOf(path);
  if (line > 0) os << ":" << line;
  os << ": " << path << ": " << oneLine(what);
  return os.str();
}

void Reader::fail(const std::string& path, const std::string& what) const {
  throw ScenarioError(message(path, what));
}

void Reader::failAll(const std::vector<std::pair<std::string, std::string>>& bad) const {
  std::string msg;
  for (const auto& [path, what] : bad) msg += (msg.empty() ? "" : "\n") + message(path, what);
  throw ScenarioError(msg);
}

YAML::Node Reader::node(const std::string& path) const {
  YAML::Node n = root_;
  for (const auto& part : split(path)) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next;
    bool found = false;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (it->first.as<std::string>() == part) {
        next = it->second;
        found = true;
        break;
      }
    }
    if (!found) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(next);  // rebind (operator= would write into the tree)
  }
  return n;
}

bool Reader::has(const std::string& path) const {
  const YAML::Node n = node(path);
  return n.IsDefined() && !n.IsNull();
}

int Reader::lineOf(const std::string& path) const {
  std::string p = path;
  while (!p.empty()) {
    const YAML::Node n = node(p);
    if (n.IsDefined() && n.Mark().line >= 0) return n.Mark().line + 1;
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p = p.substr(0, dot);
  }
  return 0;
}

YAML::Node Reader::valueOrDefault(const std::string& path) const {
  if (has(path)) return node(path);
  const KeySpec* k = findKey(path);
  if (k == nullptr || k->fallback[0] == '\0' || k->fallback[0] == '(')
    fail(path, "missing required key");
  return YAML::Load(k->fallback);
}

double Reader::toNumber(const std::string& path, const YAML::Node& n) const {
  if (!n.IsScalar()) fail(path, "expected a number");
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(path, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

double Reader::unchecked(const std::string& path) const {
  const double v = toNumber(path, valueOrDefault(path));
  record(path, v);
  return v;
}

double Reader::number(const std::string& path) const {
  const double v = toNumber(path, valueOrDefault(path));
  if (const KeySpec* k = findKey(path)) {
    const std::string bad = checkRange(*k, v);
    if (!bad.empty()) fail(path, bad);
  }
  record(path, v);
  return v;
}

long Reader::integer(const std::string& path, bool checked) const {
  const YAML::Node n = valueOrDefault(path);
  long v = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    fail(path, "expected an integer");
  }
  if (const KeySpec* k = checked ? findKey(path) : nullptr) {
    const std::string bad = checkRange(*k, static_cast<double>(v));
    if (!bad.empty()) fail(path, bad);
  }
  record(path, v);
  return v;
}

bool Reader::boolean(const std::string& path) const {
  const YAML::Node n = valueOrDefault(path);
  bool v = false;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(path, "expected true or false");
  }
  record(path, v);
  return v;
}

std::string Reader::choice(const std::string& path, const std::vector<std::string>& allowed) const {
  const YAML::Node n = valueOrDefault(path);
  if (!n.IsScalar()) fail(path, "expected one of " + join(allowed));
  const std::string v = n.Scalar();
  for (const auto& a : allowed)
    if (a == v) {
      record(path, v);
      return v;
    }
  fail(path, "expected one of " + join(allowed) + ", got '" + v + "'");
}

std::string Reader::string(const std::string& path, const char* fallback) const {
  if (!has(path)) {
    std::string v;
    if (fallback != nullptr) {
      v = fallback;
    } else {
      const YAML::Node d = valueOrDefault(path);
      v = d.IsScalar() ? d.Scalar() : "";
    }
    record(path, v);
    return v;
  }
  const YAML::Node n = node(path);
  if (!n.IsScalar()) fail(path, "expected a string");
  record(path, n.Scalar());
  return n.Scalar();
}

Vector Reader::vector(const std::string& path, int size) const {
  return toVector(path, valueOrDefault(path), size);
}

Vector Reader::toVector(const std::string& path, const YAML::Node& n, int size) const {
  if (!n.IsSequence()) fail(path, "expected a list of numbers");
  if (size >= 0 && static_cast<int>(n.size()) != size)
    fail(path, "expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
  if (n.size() == 0) fail(path, "expected a non-empty list of numbers");
  Vector v(static_cast<int>(n.size()));
  for (size_t i = 0; i < n.size(); ++i) v[static_cast<int>(i)] = toNumber(path, n[i]);
  recordVector(path, v);
  return v;
}

void Reader::recordVector(const std::string& path, const Vector& v) const {
  record(path, std::vector<double>(v.data(), v.data() + v.size()));
}

Matrix Reader::matrix(const std::string& path, int rows, int cols) const {
  const YAML::Node n = valueOrDefault(path);
  const std::string expected = "expected a scalar, " + std::to_string(rows) +
                               " diagonal entries or " + std::to_string(rows) + " rows of " +
                               std::to_string(cols);
  // the shape first: a list larger than the model's dimension is refused before any allocation
  if (n.IsSequence() && static_cast<int>(n.size()) != rows)
    fail(path, expected + ", got a list of " + std::to_string(n.size()));
  if (n.IsScalar() && rows != cols) fail(path, "a scalar is only allowed for a square matrix");
  Matrix M = Matrix::Zero(rows, cols);
  if (n.IsScalar()) {
    M.diagonal().setConstant(toNumber(path, n));
  } else if (n.IsSequence() && n.size() > 0 && n[0].IsScalar()) {
    if (rows != cols) fail(path, expected + ", got a list of " + std::to_string(n.size()));
    for (int i = 0; i < rows; ++i) M(i, i) = toNumber(path, n[i]);
  } else if (n.IsSequence()) {
    for (int i = 0; i < rows; ++i) {
      if (!n[i].IsSequence() || static_cast<int>(n[i].size()) != cols)
        fail(path,
             "row " + std::to_string(i + 1) + ": expected " + std::to_string(cols) + " numbers");
      for (int j = 0; j < cols; ++j) M(i, j) = toNumber(path, n[i][j]);
    }
  } else {
    fail(path, "expected a scalar, a list or a list of rows");
  }
  std::vector<std::vector<double>> rec(static_cast<size_t>(rows),
                                       std::vector<double>(static_cast<size_t>(cols)));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) rec[static_cast<size_t>(i)][static_cast<size_t>(j)] = M(i, j);
  record(path, rec);
  return M;
}

std::string Reader::pointer(std::string s) {
  for (auto& c : s)
    if (c == '.') c = '/';
  return s;
}

void Reader::checkTree() const { walk(root_, ""); }

void Reader::walk(const YAML::Node& n, const std::string& prefix) const {
  if (!n.IsMap()) {
    if (prefix.empty()) throw ScenarioError(file_ + ": expected a YAML map of sections");
    return;
  }
  std::map<std::string, int> seen;  // key -> 1-based line
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const int line = it->first.Mark().line + 1;
    // yaml-cpp keeps both entries of a repeated key and lookups find the first: refuse it
    const auto [first, fresh] = seen.emplace(key, line);
    if (!fresh)
      throw ScenarioError(file_ + ":" + std::to_string(line) + ": " + path +
                          ": duplicate key (first given at line " + std::to_string(first->second) +
                          ")");
    const bool leaf = findKey(path) != nullptr;
    // a section: some known key starts with "path."
    bool section = false;
    if (!leaf)
      for (const auto& k : scenarioKeys())
        if (k.path.rfind(path + ".", 0) == 0) section = true;
    if (!leaf && !section) {
      std::ostringstream os;
      os << file_ << ":" << line << ": " << path
         << ": unknown key (see docs/scenario-reference.md)";
      throw ScenarioError(os.str());
    }
    if (leaf) {
      // an empty value ("K_v:") is an error, not the default
      if (it->second.IsNull()) fail(path, "expected a value, got nothing");
      continue;
    }
    if (it->second.IsNull()) continue;  // an empty section
    if (!it->second.IsMap()) fail(path, "expected a map (a section)");
    walk(it->second, path);
  }
}

std::string applyOverride(YAML::Node root, const std::string& file, const std::string& ov) {
  const std::string where = file + ": --set " + ov + ": ";
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) throw ScenarioError(where + "expected KEY=VALUE");
  const std::string path = ov.substr(0, eq);
  const std::string text = ov.substr(eq + 1);
  if (findKey(path) == nullptr)
    throw ScenarioError(where + path + ": unknown key (see docs/scenario-reference.md)");
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(where + path + ": value is not YAML: " + e.msg);
  }
  // nothing after '=' is an error; an explicit null (or ~) removes the key: its default applies
  if (text.find_first_not_of(" \t") == std::string::npos)
    throw ScenarioError(where + path + ": expected a value, got nothing (null removes the key)");
  const bool remove = value.IsNull();
  const auto parts = split(path);
  std::function<void(YAML::Node, size_t)> set = [&](YAML::Node n, size_t i) {
    if (i + 1 == parts.size()) {
      if (remove)
        n.remove(parts[i]);
      else
        n[parts[i]] = value;
      return;
    }
    if (remove && !n[parts[i]].IsMap()) return;  // nothing to remove
    if (!n[parts[i]].IsMap()) n[parts[i]] = YAML::Node(YAML::NodeType::Map);
    set(n[parts[i]], i + 1);
  };
  set(root, 0);
  return path;
}

}  // namespace apfc::scenario
