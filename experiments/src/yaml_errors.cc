#include "yaml_errors.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace nbv::experiments::internal {
namespace {

std::string TypeName(const std::string&) { return "a string"; }
std::string TypeName(double) { return "a number"; }
std::string TypeName(int) { return "an integer"; }
std::string TypeName(bool) { return "true or false"; }

std::string Qualified(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": cannot read: no such file");
  if (!fs::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": cannot read: not a regular file (a directory?)");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxYamlFileBytes) {
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes is more than a config "
                             "or model-set file may have (" + std::to_string(kMaxYamlFileBytes) +
                             " bytes)");
  }
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot read: " + std::strerror(errno) +
                             " (check the file's permissions)");
  }
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << path << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
       << ": malformed YAML: " << e.msg;
    throw std::runtime_error(os.str());
  }
}

void Fail(const std::string& path, const YAML::Node& node, const std::string& message) {
  std::ostringstream os;
  os << path;
  if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
  os << ": " << message;
  throw std::runtime_error(os.str());
}

std::string KeyName(const std::string& path, const YAML::Node& key, const std::string& where) {
  if (!key.IsScalar()) {
    Fail(path, key, "a key of " + (where.empty() ? std::string("the file") : "'" + where + "'") +
                        " is a list or map (e.g. written with '? '); keys must be plain names");
  }
  return key.Scalar();
}

void RejectDuplicateKeys(const std::string& path, const YAML::Node& map, const std::string& where) {
  if (!map.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) continue;
    const std::string key = entry.first.Scalar();
    const int line = entry.first.Mark().line + 1;
    const auto [it, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      Fail(path, entry.first,
           "key '" + Qualified(where, key) + "' is given twice (first on line " +
               std::to_string(it->second) + "); remove one");
    }
  }
}

void RequireKeys(const std::string& path, const YAML::Node& map, const std::string& where,
                 std::initializer_list<const char*> required,
                 std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) Fail(path, map, (where.empty() ? "the file" : where) + " must be a map");
  RejectDuplicateKeys(path, map, where);
  for (const char* key : required) {
    if (!map[key]) Fail(path, map, "missing key '" + Qualified(where, key) + "'");
  }
  for (const auto& entry : map) {
    const std::string key = KeyName(path, entry.first, where);
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      Fail(path, entry.first, "unknown key '" + Qualified(where, key) + "' (allowed: " + list + ")");
    }
  }
}

template <typename T>
T Get(const std::string& path, const YAML::Node& map, const std::string& where,
      const std::string& key) {
  const YAML::Node node = map[key];
  if (!node) Fail(path, map, "missing key '" + Qualified(where, key) + "'");
  try {
    if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
    return node.as<T>();
  } catch (const YAML::Exception&) {
    Fail(path, node, "key '" + Qualified(where, key) + "' must be " + TypeName(T{}) +
                         (node.IsScalar() ? ", got '" + node.Scalar() + "'" : ""));
  }
}

template std::string Get<std::string>(const std::string&, const YAML::Node&, const std::string&,
                                      const std::string&);
template double Get<double>(const std::string&, const YAML::Node&, const std::string&,
                            const std::string&);
template int Get<int>(const std::string&, const YAML::Node&, const std::string&,
                      const std::string&);
template bool Get<bool>(const std::string&, const YAML::Node&, const std::string&,
                        const std::string&);

Eigen::Vector3d GetVector3(const std::string& path, const YAML::Node& map,
                           const std::string& where, const std::string& key) {
  const YAML::Node node = map[key];
  if (!node) Fail(path, map, "missing key '" + Qualified(where, key) + "'");
  if (!node.IsSequence() || node.size() != 3) {
    Fail(path, node, "key '" + Qualified(where, key) + "' must be a list of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail(path, node[i], "key '" + Qualified(where, key) + "[" + std::to_string(i) +
                              "]' must be a number, got '" + node[i].Scalar() + "'");
    }
  }
  return v;
}

}  // namespace nbv::experiments::internal
