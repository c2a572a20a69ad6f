#pragma once

#include <optional>
#include <sstream>
#include <stdexcept>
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
      Check(nv.name(), static_cast<double>(v), b, std::is_integral_v<T>);
    } else {
      int k = 0;
      for (const auto& item : v) {
        Check(std::string(nv.name()) + "[" + std::to_string(k++) + "]", static_cast<double>(item), b,
              false);
      }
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
  // An integer field's value and range print as integers.
  void Check(const std::string& name, double v, const Bounds& b, bool integral) const {
    if (v >= b.min && v <= b.max) return;
    std::ostringstream os;
    os << prefix_ << name << " = ";
    if (integral) {
      os << static_cast<long long>(v) << " is out of range [" << static_cast<long long>(b.min)
         << ", " << static_cast<long long>(b.max) << "]";
    } else {
      os << v << " is out of range " << RangeText(b);
    }
    throw std::invalid_argument(os.str());
  }
  std::string prefix_;
};

// Visits a Serialize and keeps the Bounds listed with the field at address `target`.
class BoundsLookupArchive {
 public:
  explicit BoundsLookupArchive(const void* target) : target_(target) {}

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    if constexpr (requires { nv.value()->Serialize(this); }) nv.value()->Serialize(this);
  }
  template <typename T>
  void Visit(const NameValue<T>& nv, const Bounds& b) {
    if (static_cast<const void*>(nv.value()) == target_) found_ = b;
  }
  template <typename T, typename Constraint>
  void Visit(const NameValue<T>&, const Constraint&) {}
  template <typename F>
  void Section(const char*, F&& visit) {
    visit(this);
  }
  const std::optional<Bounds>& found() const { return found_; }

 private:
  const void* target_;
  std::optional<Bounds> found_;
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

/// The Bounds that `options`' Serialize lists `field` with; `field` is a member of
/// `options` (or of a struct nested in it). A flat config key that sets a field of a core
/// option struct takes its range from here, so the struct's Serialize stays the one place
/// that range is written. Throws std::logic_error if Serialize lists `field` with no Bounds.
template <typename T, typename F>
Bounds BoundsOf(T& options, const F& field) {
  internal::BoundsLookupArchive a(&field);
  options.Serialize(&a);
  if (!a.found()) {
    throw std::logic_error("BoundsOf: the field is not listed with Bounds in its Serialize");
  }
  return *a.found();
}

/// Visits `field`, a member of `owner` (or of a struct nested in it), under the flat key
/// `key` with the Bounds owner's Serialize lists it with: how a config section that is one
/// flat map over several option structs names their fields.
template <typename Archive, typename S, typename T>
void VisitWithRangeOf(Archive* a, const char* key, S& owner, T& field) {
  a->Visit(MakeNameValue(key, &field), BoundsOf(owner, field));
}

}  // namespace nbv
