#pragma once

#include <concepts>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/name_value.h"

namespace nbv::internal {

/// An archive for `Serialize(Archive*)` that writes every visited field as "name=value"
/// (doubles to 17 digits, nested structs in braces) into one text: the input of a
/// fingerprint hash. Everything a struct's Serialize lists is in the text, so a field
/// added to the list cannot be left out of the fingerprint.
class FingerprintArchive {
 public:
  FingerprintArchive() { text_.precision(17); }

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    text_ << ' ' << nv.name() << '=';
    Write(*nv.value());
  }

  /// The constraints a field carries do not decide the database: only its value is kept.
  template <typename T, typename Constraint>
  void Visit(const NameValue<T>& nv, const Constraint&) {
    Visit(nv);
  }

  /// The fields `visit(archive)` visits, in braces after `name`.
  template <typename F>
  void Section(const char* name, F&& visit) {
    text_ << ' ' << name << "={";
    visit(this);
    text_ << " }";
  }

  std::string text() const { return text_.str(); }

 private:
  template <typename T>
  void Write(T& value) {
    if constexpr (requires { value.Serialize(this); }) {
      text_ << '{';
      value.Serialize(this);
      text_ << " }";
    } else if constexpr (std::is_enum_v<T>) {
      text_ << static_cast<long long>(value);
    } else if constexpr (std::is_arithmetic_v<T>) {
      text_ << value;
    } else if constexpr (std::is_same_v<T, std::string>) {
      text_ << '"' << value << '"';
    } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      Write(value.matrix());
    } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
      text_ << '[';
      for (Eigen::Index i = 0; i < value.size(); ++i) text_ << (i ? "," : "") << value(i);
      text_ << ']';
    } else {
      text_ << '[';
      bool first = true;
      for (auto& item : value) {
        if (!first) text_ << ',';
        first = false;
        Write(item);
      }
      text_ << ']';
    }
  }
  std::ostringstream text_;
};

}  // namespace nbv::internal
