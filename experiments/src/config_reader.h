#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace nbv::experiments::internal {

/// Reads one YAML map of a config file, key by key, with the checks a user needs: every
/// error names the file, the line, the dotted key, the bad value and what is allowed.
/// Keys read are remembered; Finish() rejects any key that no one read (a typo must not
/// become a silent default). Sections nest: Sub("planner") reads "planner.*".
class ConfigReader {
 public:
  /// `node` must be a map (or null/undefined, read as an empty map) without a repeated key.
  ConfigReader(std::string path, YAML::Node node, std::string prefix = "");
  ConfigReader(ConfigReader&&) = default;
  ~ConfigReader();

  /// Whether `key` is present with a value (not absent, not null).
  bool Has(const std::string& key) const;
  /// Like Has, but a key present with no value (`key:`, `key: ~`) is an error: an empty
  /// value must not silently become the default. (Paths and sections may be null.)
  bool Given(const std::string& key) const;

  double Number(const std::string& key, double fallback, double min, double max);
  double Number(const std::string& key, double min, double max);  ///< required
  int Integer(const std::string& key, int fallback, int min, int max);
  int Integer(const std::string& key, int min, int max);            ///< required
  std::uint64_t Seed(const std::string& key, std::uint64_t fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::string String(const std::string& key);                        ///< required
  /// A string that must be one of `allowed`.
  std::string Choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed);
  /// A list of strings each in `allowed` (empty allowed = any), at most kMaxListLength.
  std::vector<std::string> Choices(const std::string& key, std::vector<std::string> fallback,
                                   std::initializer_list<const char*> allowed);
  /// A path, resolved against the config file's folder when relative. An empty fallback is
  /// recorded as null (~), which reads back as absent (null is allowed for a path: none).
  std::string Path(const std::string& key, const std::string& fallback);
  std::string Path(const std::string& key);  ///< required
  /// A list of numbers each in [min, max] (empty when absent), at most kMaxListLength.
  std::vector<double> Numbers(const std::string& key, double min, double max);
  /// A list of exactly `fallback.size()` numbers each in [min, max]; `fallback` when absent.
  std::vector<double> Numbers(const std::string& key, const std::vector<double>& fallback,
                              double min, double max);
  /// A list of exactly three numbers.
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback);

  /// The nested map at `key` (empty when absent or null).
  ConfigReader Sub(const std::string& key);
  /// Marks `key` read without reading it (a section another backend owns).
  void Ignore(const std::string& key);

  /// Throws for every key present but never read.
  void Finish();

  /// Every value read so far, defaults included, as a YAML tree of the same shape: the
  /// config "as resolved", written into each run directory.
  YAML::Node resolved() const { return resolved_; }
  /// Records `value` as the resolved value of `key` (for defaults computed by the caller).
  template <typename T>
  T Record(const std::string& key, const T& value) {
    resolved_[key] = value;
    return value;
  }

  /// "FILE:LINE: message" for the key (or the section when the key is absent).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  std::string Qualified(const std::string& key) const;
  const std::string& path() const { return path_; }

 private:
  YAML::Node Required(const std::string& key) const;
  std::string path_;
  YAML::Node resolved_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> read_;
};

/// The longest value ApplyOverride takes (characters).
inline constexpr std::size_t kMaxOverrideBytes = 64 * 1024;

/// Applies "a.b.c=value" to a parsed YAML tree (the value parsed as YAML, so numbers,
/// booleans and [lists] keep their types); creates missing maps. Throws naming the
/// override when it is malformed (no '=', an empty key segment, an empty value, a value
/// longer than kMaxOverrideBytes) or a
/// parent on the path is not a map.
void ApplyOverride(YAML::Node& root, const std::string& assignment);

}  // namespace nbv::experiments::internal
