#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "config_reader.h"
#include "nbv/core/name_value.h"

namespace nbv::experiments::internal {

/// The archive that fills an options struct from one YAML map through the struct's
/// `Serialize(Archive*)` (Drake's `YamlReadArchive`): each visited field is read from the
/// key of its name, or keeps its value when the key is absent; the constraint given with
/// it (Bounds, Choices, EnumNames, IsPath) is checked here, with the file, line and dotted
/// key in the message. Every value, read or default, is recorded in the reader's resolved
/// tree; keys that no field claims are an error (ConfigReader::Finish, called by Read()).
/// Nested structs with a Serialize, and `Section(name, visit)`, read sub-maps.
class YamlReadArchive {
 public:
  explicit YamlReadArchive(ConfigReader* reader) : r_(reader) {}

  /// Reads every field `options.Serialize` lists from the reader's map, then rejects the
  /// keys no field claimed.
  template <typename T>
  static void Read(ConfigReader& reader, T* options) {
    YamlReadArchive a(&reader);
    options->Serialize(&a);
    reader.Finish();
  }
  template <typename T>
  static void Read(ConfigReader&& reader, T* options) {
    Read(reader, options);
  }

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    ReadValue(nv.name(), nv.value(), Bounds{-kInf, kInf});
  }
  template <typename T>
  void Visit(const NameValue<T>& nv, const Bounds& bounds) {
    ReadValue(nv.name(), nv.value(), bounds);
  }
  void Visit(const NameValue<std::string>& nv, const Choices& choices) {
    const std::string v = r_->String(nv.name(), nv.get_value());
    RequireChoice(nv.name(), "value", v, choices);
    nv.set_value(v);
  }
  void Visit(const NameValue<std::vector<std::string>>& nv, const Choices& choices) {
    const std::vector<std::string> v = r_->Choices(nv.name(), nv.get_value(), {});
    for (const std::string& item : v) RequireChoice(nv.name(), "entry", item, choices);
    nv.set_value(v);
  }
  void Visit(const NameValue<std::string>& nv, IsPath) {
    nv.set_value(r_->Path(nv.name(), nv.get_value()));
  }
  template <typename E>
  void Visit(const NameValue<E>& nv, const EnumNames<E>& e) {
    const char* current = "";
    Choices choices;
    for (const auto& [name, value] : e.names) {
      if (value == nv.get_value()) current = name;
      choices.allowed.push_back(name);
    }
    const std::string v = r_->String(nv.name(), current);
    RequireChoice(nv.name(), "value", v, choices);
    for (const auto& [name, value] : e.names) {
      if (v == name) nv.set_value(value);
    }
  }
  /// The fields `visit(archive)` visits, read from the sub-map `name`.
  template <typename F>
  void Section(const char* name, F&& visit) {
    ConfigReader sub = r_->Sub(name);
    YamlReadArchive a(&sub);
    visit(&a);
    sub.Finish();
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  void RequireChoice(const char* key, const char* what, const std::string& v,
                     const Choices& choices) {
    std::string list;
    for (const std::string& a : choices.allowed) {
      if (v == a) return;
      list += (list.empty() ? "" : ", ") + a;
    }
    r_->Fail(key, std::string(what) + " '" + v + "' is not one of: " + list);
  }

  static int ToInt(double bound) {
    if (bound <= std::numeric_limits<int>::lowest()) return std::numeric_limits<int>::lowest();
    if (bound >= std::numeric_limits<int>::max()) return std::numeric_limits<int>::max();
    return static_cast<int>(bound);
  }

  template <typename T>
  void ReadValue(const char* key, T* value, const Bounds& b) {
    if constexpr (requires { value->Serialize(this); }) {
      Section(key, [value](auto* a) { value->Serialize(a); });
    } else if constexpr (std::is_same_v<T, bool>) {
      *value = r_->Bool(key, *value);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      *value = r_->Seed(key, *value);
    } else if constexpr (std::is_same_v<T, unsigned int>) {
      const std::uint64_t seed = r_->Seed(key, *value);
      if (seed > std::numeric_limits<unsigned int>::max()) {
        r_->Fail(key, "value " + std::to_string(seed) + " is not a 32-bit seed (0 to " +
                          std::to_string(std::numeric_limits<unsigned int>::max()) + ")");
      }
      *value = static_cast<unsigned int>(seed);
    } else if constexpr (std::is_same_v<T, int>) {
      *value = r_->Integer(key, *value, ToInt(b.min), ToInt(b.max));
    } else if constexpr (std::is_same_v<T, double>) {
      *value = r_->Number(key, *value, b.min, b.max);
    } else if constexpr (std::is_same_v<T, std::string>) {
      *value = r_->String(key, *value);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (r_->Given(key)) {
        *value = r_->Numbers(key, b.min, b.max);
      } else {
        r_->Ignore(key);
        r_->Record(key, *value);
      }
    } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      // [x, y, z, roll, pitch, yaw] (m, rad): R = Rz(yaw) Ry(pitch) Rx(roll).
      const Eigen::Vector3d rpy = value->linear().eulerAngles(2, 1, 0).reverse();
      const Eigen::Vector3d t = value->translation();
      const bool identity_rotation = value->linear().isIdentity(0.0);
      const std::vector<double> fallback = {t.x(), t.y(), t.z(),
                                            identity_rotation ? 0.0 : rpy.x(),
                                            identity_rotation ? 0.0 : rpy.y(),
                                            identity_rotation ? 0.0 : rpy.z()};
      const std::vector<double> v = r_->Numbers(key, fallback, b.min, b.max);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      X.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      if (r_->Has(key)) *value = X;
    } else {
      static_assert(std::is_base_of_v<Eigen::MatrixBase<T>, T>, "a type the archive cannot read");
      // A fixed-size vector: a list of exactly that many numbers.
      const std::vector<double> fallback(value->data(), value->data() + value->size());
      const std::vector<double> v = r_->Numbers(key, fallback, b.min, b.max);
      for (Eigen::Index i = 0; i < value->size(); ++i) (*value)(i) = v[i];
    }
  }

  ConfigReader* r_;
};

}  // namespace nbv::experiments::internal
