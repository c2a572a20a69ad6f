#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace nbv::experiments::internal {

/// The largest config or model-set file LoadYamlFile parses (bytes): yaml-cpp needs ~300
/// bytes of memory per byte of a long list, so a runaway file must fail before parsing.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 256 * 1024;
/// The longest list a config key may hold (entries).
inline constexpr std::size_t kMaxListLength = 10000;

/// Parses a YAML file; throws std::runtime_error "FILE:LINE:COL: ..." on a syntax error
/// and "FILE: cannot read: <reason>" when it is missing, not a file or unreadable, or
/// larger than kMaxYamlFileBytes.
YAML::Node LoadYamlFile(const std::string& path);

/// Throws "FILE:LINE: message" for the node (line numbers are 1-based).
[[noreturn]] void Fail(const std::string& path, const YAML::Node& node, const std::string& message);

/// The name of a map entry's key, or "FILE:LINE: a key of WHERE is a list or map ..." when
/// it is not a plain scalar (YAML allows any node as a key, '? - a' makes a list one).
std::string KeyName(const std::string& path, const YAML::Node& key, const std::string& where);

/// Throws "FILE:LINE: key 'WHERE.KEY' is given twice (first on line N)" when a key of
/// `map` repeats (yaml-cpp keeps both and reads the first). Does nothing for a non-map.
void RejectDuplicateKeys(const std::string& path, const YAML::Node& map, const std::string& where);

/// Checks that `map` has every key in `required` and no key outside `allowed`; an unknown
/// key is an error naming it and listing the allowed ones, a repeated key too
/// (RejectDuplicateKeys). `where` prefixes key names.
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
