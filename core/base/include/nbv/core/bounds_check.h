#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "nbv/core/check.h"
#include "nbv/core/name_value.h"

namespace nbv {
namespace internal {

// Visits a Serialize and throws for the first field outside the Bounds it is listed with.
class BoundsCheckArchive {
 public:
  explicit BoundsCheckArchive(std::string prefix) : prefix_(std::move(prefix)) {}

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    if constexpr (requires { nv.value()->Serialize(this); }) {
      Section(nv.name(), [&nv](auto* a) { nv.value()->Serialize(a); });
    }
  }
  template <typename T>
  void Visit(const NameValue<T>& nv, const Bounds& b) {
    const T& v = nv.get_value();
    if constexpr (std::is_arithmetic_v<T>) {
      Check(nv.name(), static_cast<double>(v), b);
    } else {
      for (const auto& item : v) Check(nv.name(), static_cast<double>(item), b);
    }
  }
  template <typename T, typename Constraint>
  void Visit(const NameValue<T>&, const Constraint&) {}
  template <typename F>
  void Section(const char* name, F&& visit) {
    BoundsCheckArchive a(prefix_ + name + ".");
    visit(&a);
  }

 private:
  void Check(const char* name, double v, const Bounds& b) const {
    NBV_THROW_UNLESS(v >= b.min && v <= b.max,
                     prefix_ << name << " = " << v << " is out of range [" << b.min << ", "
                             << b.max << "]");
  }
  std::string prefix_;
};

}  // namespace internal

/// Throws std::invalid_argument "<prefix><field> = <value> is out of range [min, max]" for
/// the first field of `options` outside the Bounds its Serialize lists it with (nested
/// structs and sections included): a Validate() checks the ranges the loader checks, from
/// the same list. NaN is out of every range.
template <typename T>
void ThrowUnlessInBounds(T options, const std::string& prefix = "") {
  internal::BoundsCheckArchive a(prefix);
  options.Serialize(&a);
}

}  // namespace nbv
