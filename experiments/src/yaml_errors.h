#pragma once

#include <initializer_list>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace nbv::experiments::internal {

/// Parses a YAML file; throws std::runtime_error "FILE:LINE:COL: ..." on a syntax error
/// and "FILE: cannot read" when it is missing.
YAML::Node LoadYamlFile(const std::string& path);

/// Throws "FILE:LINE: message" for the node (line numbers are 1-based).
[[noreturn]] void Fail(const std::string& path, const YAML::Node& node, const std::string& message);

/// Checks that `map` has every key in `required` and no key outside `allowed`; an unknown
/// key is an error naming it and listing the allowed ones. `where` prefixes key names.
void RequireKeys(const std::string& path, const YAML::Node& map, const std::string& where,
                 std::initializer_list<const char*> required,
                 std::initializer_list<const char*> allowed);

/// map[key] converted to T, or an error naming file, line, key and the expected type.
template <typename T>
T Get(const std::string& path, const YAML::Node& map, const std::string& where,
      const std::string& key);

/// A list of three numbers.
Eigen::Vector3d GetVector3(const std::string& path, const YAML::Node& map,
                           const std::string& where, const std::string& key);

}  // namespace nbv::experiments::internal
