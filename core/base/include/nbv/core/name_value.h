#pragma once

/// A field and its name, the unit an options struct's `Serialize` visits (Drake's
/// `common/name_value.h`). Each options struct lists its fields once:
///
///   template <typename Archive>
///   void Serialize(Archive* a) {
///     a->Visit(NBV_NVP(num_particles));
///     a->Visit(NBV_NVP(motion_sigma_per_sqrt_s));
///   }
///
/// and every archive -- the YAML loader and writer of experiments/, the training
/// fingerprint of core -- reads or writes the fields from that one list. Core knows no
/// file format: archives live where their format does.

#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace nbv {

/// A non-owning (name, pointer) pair; `name` must outlive the pair (a string literal).
template <typename T>
class NameValue {
 public:
  using value_type = T;
  NameValue(const char* name, T* value) : name_(name), value_(value) {}
  const char* name() const { return name_; }
  T* value() const { return value_; }
  const T& get_value() const { return *value_; }
  void set_value(const T& value) const { *value_ = value; }

 private:
  const char* name_;
  T* value_;
};

template <typename T>
NameValue<T> MakeNameValue(const char* name, T* value) {
  return NameValue<T>(name, value);
}

/// What a field may hold, given with it to `Visit` when it is more than its type says; an
/// archive that reads input (the YAML loader) checks it and names the key, the others
/// ignore it. The one place the range of a config value is written.
struct Bounds {
  double min;  ///< closed range [min, max]; applies to each entry of a list
  double max;
};
/// Ends of Bounds for open ranges: the smallest positive double stands for "> 0", the
/// largest finite double for "finite" (RangeText shows them as "(0" and "inf)").
inline constexpr double kAboveZero = std::numeric_limits<double>::denorm_min();
inline constexpr double kFiniteMax = std::numeric_limits<double>::max();

/// "[min, max]" as a reader should see it: a min that is the smallest positive double
/// (how "> 0" is written) reads "(0", a max that is the largest finite double or infinity
/// reads "inf)".
inline std::string RangeText(double min, double max) {
  std::ostringstream os;
  if (min == kAboveZero) {
    os << "(0";
  } else {
    os << '[' << min;
  }
  os << ", ";
  if (max >= kFiniteMax) {
    os << "inf)";
  } else {
    os << max << ']';
  }
  return os.str();
}
inline std::string RangeText(const Bounds& b) { return RangeText(b.min, b.max); }
/// A string (or each string of a list) must be one of these.
struct Choices {
  std::vector<std::string> allowed;
};
/// An enum read and written by name.
template <typename E>
struct EnumNames {
  std::vector<std::pair<const char*, E>> names;
};
/// A file path: read relative to the config file's folder.
struct IsPath {};

}  // namespace nbv

/// NBV_NVP(field): the member `field` of *this, named "field".
#define NBV_NVP(field) ::nbv::MakeNameValue(#field, &(field))
