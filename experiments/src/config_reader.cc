#include "config_reader.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "nbv/core/name_value.h"
#include "yaml_errors.h"

namespace nbv::experiments::internal {
namespace fs = std::filesystem;

namespace {

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

template <typename T>
std::string Text(T value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

}  // namespace

ConfigReader::ConfigReader(std::string path, YAML::Node node, std::string prefix)
    : path_(std::move(path)), resolved_(YAML::NodeType::Map), node_(node), prefix_(std::move(prefix)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    ::nbv::experiments::internal::Fail(
        path_, node_, "'" + (prefix_.empty() ? std::string("the file") : prefix_) +
                          "' must be a map of keys, got " + Describe(node_));
  }
  RejectDuplicateKeys(path_, node_, prefix_);
}

ConfigReader::~ConfigReader() = default;

std::string ConfigReader::Qualified(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

bool ConfigReader::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

bool ConfigReader::Given(const std::string& key) const {
  if (node_.IsMap() && node_[key].IsDefined() && node_[key].IsNull()) {
    Fail(key, "has no value (empty or ~); give a value, or remove the key for the default");
  }
  return Has(key);
}

void ConfigReader::Fail(const std::string& key, const std::string& message) const {
  YAML::Node at = node_.IsMap() && node_[key].IsDefined() ? node_[key] : node_;
  // An alias (*name) has the mark of its anchor, which can be far above, and an empty
  // value the mark of what follows it: then cite the line of the key.
  if (node_.IsMap() && node_[key].IsDefined()) {
    for (const auto& entry : node_) {
      if (entry.first.IsScalar() && entry.first.Scalar() == key &&
          (at.IsNull() || at.Mark().line < entry.first.Mark().line)) {
        at.reset(entry.first);  // reset, not =: assignment would write into the tree
      }
    }
  }
  ::nbv::experiments::internal::Fail(path_, at, "key '" + Qualified(key) + "': " + message);
}

YAML::Node ConfigReader::Required(const std::string& key) const {
  if (!Given(key)) {
    ::nbv::experiments::internal::Fail(path_, node_, "missing required key '" + Qualified(key) + "'");
  }
  return node_[key];
}

double ConfigReader::Number(const std::string& key, double min, double max) {
  const YAML::Node n = Required(key);
  read_.insert(key);
  double v = 0;
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be a number, got " + Describe(n));
  }
  if (!std::isfinite(v) || v < min || v > max) {
    Fail(key, "value " + Text(v) + " is out of range " + RangeText(min, max));
  }
  return Record(key, v);
}

double ConfigReader::Number(const std::string& key, double fallback, double min, double max) {
  if (!Given(key)) {
    read_.insert(key);
    return Record(key, fallback);
  }
  return Number(key, min, max);
}

int ConfigReader::Integer(const std::string& key, int min, int max) {
  const YAML::Node n = Required(key);
  read_.insert(key);
  long long v = 0;
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be an integer, got " + Describe(n));
  }
  if (v < min || v > max) {
    Fail(key, "value " + Text(v) + " is out of range " + "[" + Text(min) + ", " + Text(max) + "]");
  }
  return Record(key, static_cast<int>(v));
}

int ConfigReader::Integer(const std::string& key, int fallback, int min, int max) {
  if (!Given(key)) {
    read_.insert(key);
    return Record(key, fallback);
  }
  return Integer(key, min, max);
}

std::uint64_t ConfigReader::Seed(const std::string& key, std::uint64_t fallback) {
  read_.insert(key);
  if (!Given(key)) return Record(key, fallback);
  const YAML::Node n = node_[key];
  try {
    if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') throw YAML::BadConversion(n.Mark());
    return Record(key, n.as<std::uint64_t>());
  } catch (const YAML::Exception&) {
    Fail(key, "must be a non-negative integer, got " + Describe(n));
  }
}

bool ConfigReader::Bool(const std::string& key, bool fallback) {
  read_.insert(key);
  if (!Given(key)) return Record(key, fallback);
  const YAML::Node n = node_[key];
  try {
    if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
    return Record(key, n.as<bool>());
  } catch (const YAML::Exception&) {
    Fail(key, "must be true or false, got " + Describe(n));
  }
}

std::string ConfigReader::String(const std::string& key) {
  const YAML::Node n = Required(key);
  read_.insert(key);
  if (!n.IsScalar()) Fail(key, "must be a string, got " + Describe(n));
  return Record(key, n.Scalar());
}

std::string ConfigReader::String(const std::string& key, const std::string& fallback) {
  if (!Given(key)) {
    read_.insert(key);
    return Record(key, fallback);
  }
  return String(key);
}

std::string ConfigReader::Choice(const std::string& key, const std::string& fallback,
                                 std::initializer_list<const char*> allowed) {
  const std::string v = String(key, fallback);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  Fail(key, "value '" + v + "' is not one of: " + list);
}

std::vector<std::string> ConfigReader::Choices(const std::string& key,
                                               std::vector<std::string> fallback,
                                               std::initializer_list<const char*> allowed) {
  read_.insert(key);
  if (!Given(key)) return Record(key, fallback);
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() == 0) Fail(key, "must be a non-empty list of strings");
  if (n.size() > kMaxListLength) {
    Fail(key, "has " + std::to_string(n.size()) + " entries, more than " +
                  std::to_string(kMaxListLength));
  }
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) Fail(key, "every entry must be a string, got " + Describe(item));
    const std::string v = item.Scalar();
    bool ok = allowed.size() == 0;
    std::string list;
    for (const char* a : allowed) {
      ok = ok || v == a;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!ok) Fail(key, "entry '" + v + "' is not one of: " + list);
    out.push_back(v);
  }
  return Record(key, out);
}

std::string ConfigReader::Path(const std::string& key) {
  const std::string v = String(key);
  if (v.empty()) Fail(key, "must be a non-empty path");
  fs::path p(v);
  if (p.is_relative()) p = fs::absolute(path_).parent_path() / p;
  return Record(key, p.lexically_normal().string());
}

std::string ConfigReader::Path(const std::string& key, const std::string& fallback) {
  if (!Has(key)) {
    read_.insert(key);
    if (fallback.empty()) {
      resolved_[key] = YAML::Node(YAML::NodeType::Null);  // "~": no path, read back as absent
      return fallback;
    }
    fs::path p(fallback);
    if (p.is_relative()) p = fs::absolute(path_).parent_path() / p;
    return Record(key, p.lexically_normal().string());
  }
  return Path(key);
}

std::vector<double> ConfigReader::Numbers(const std::string& key, double min, double max) {
  read_.insert(key);
  std::vector<double> out;
  if (!Given(key)) return Record(key, out);
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) Fail(key, "must be a list of numbers, got " + Describe(list));
  if (list.size() > kMaxListLength) {
    Fail(key, "has " + std::to_string(list.size()) + " entries, more than " +
                  std::to_string(kMaxListLength));
  }
  for (const auto& item : list) {
    double v = 0;
    try {
      if (!item.IsScalar()) throw YAML::BadConversion(item.Mark());
      v = item.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "every entry must be a number, got " + Describe(item));
    }
    if (!std::isfinite(v) || v < min || v > max) {
      Fail(key, "entry " + Text(v) + " is out of range " + RangeText(min, max));
    }
    out.push_back(v);
  }
  return Record(key, out);
}

std::vector<double> ConfigReader::Numbers(const std::string& key,
                                          const std::vector<double>& fallback, double min,
                                          double max) {
  if (!Given(key)) {
    read_.insert(key);
    return Record(key, fallback);
  }
  std::vector<double> v = Numbers(key, min, max);
  if (v.size() != fallback.size()) {
    Fail(key, "must list " + std::to_string(fallback.size()) + " numbers, got " +
                  std::to_string(v.size()));
  }
  return v;
}

Eigen::Vector3d ConfigReader::Vector3(const std::string& key, const Eigen::Vector3d& fallback) {
  read_.insert(key);
  const Eigen::Vector3d v = Given(key) ? GetVector3(path_, node_, prefix_, key) : fallback;
  Record(key, std::vector<double>{v.x(), v.y(), v.z()});
  return v;
}

ConfigReader ConfigReader::Sub(const std::string& key) {
  read_.insert(key);
  ConfigReader sub(path_, Has(key) ? node_[key] : YAML::Node(), Qualified(key));
  resolved_[key] = sub.resolved_;  // aliases: the section fills in as it is read
  return sub;
}

void ConfigReader::Ignore(const std::string& key) { read_.insert(key); }

void ConfigReader::Finish() {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = ::nbv::experiments::internal::KeyName(path_, entry.first, prefix_);
    if (read_.count(key) == 0) {
      std::string known;
      for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
      ::nbv::experiments::internal::Fail(
          path_, entry.first,
          "unknown key '" + Qualified(key) + "' (allowed here: " + known + ")");
    }
  }
}

void ApplyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::runtime_error("--set '" + assignment + "': expected key=value, e.g. seed=3");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (text.size() > kMaxOverrideBytes) {
    throw std::runtime_error("--set '" + key + "=...': the value has " +
                             std::to_string(text.size()) + " characters, more than " +
                             std::to_string(kMaxOverrideBytes));
  }
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw std::runtime_error("--set '" + assignment + "': no value after '=' (an empty value "
                             "is not the default: give one, or leave the key out)");
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("--set '" + assignment + "': value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw std::runtime_error("--set '" + assignment + "': empty key segment");
    parts.push_back(part);
  }
  // yaml-cpp nodes are handles; walk with copies that alias the tree.
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (node[parts[i]].IsDefined() && !node[parts[i]].IsNull() && !node[parts[i]].IsMap()) {
      throw std::runtime_error("--set '" + assignment + "': '" + parts[i] +
                               "' is not a section (map) in the config");
    }
    if (!node[parts[i]].IsDefined() || node[parts[i]].IsNull()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[parts[i]]);
  }
  node[parts.back()] = value;
}

}  // namespace nbv::experiments::internal
