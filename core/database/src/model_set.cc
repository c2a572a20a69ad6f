#include "nbv/core/model_set.h"

#include "nbv/core/internal/prior_checks.h"

#include "nbv/core/internal/binary_io.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace nbv {
namespace {

// The fingerprint's input: each field as text with a terminating NUL, in order.
void Append(std::string& bytes, const std::string& text) {
  bytes.append(text);
  bytes.push_back('\0');
}

void Append(std::string& bytes, double value) {
  std::ostringstream os;
  os << std::setprecision(17) << value;
  Append(bytes, os.str());
}

}  // namespace

bool ModelSpec::IsSafeName(const std::string& name) {
  if (name.empty() || name.size() > static_cast<size_t>(kMaxNameLength)) return false;
  auto alnum = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
  };
  if (!alnum(name[0])) return false;
  for (char c : name) {
    if (!alnum(c) && c != '_' && c != '.' && c != '-') return false;
  }
  return true;
}

void ModelSet::Validate() const {
  const std::string where = source_path.empty() ? std::string("model set")
                                                : "model set '" + source_path + "'";
  if (models.empty()) throw std::invalid_argument(where + ": has no models");
  std::set<std::string> names;
  double sum = 0.0;
  for (size_t i = 0; i < models.size(); ++i) {
    const ModelSpec& m = models[i];
    const std::string id = where + ", model " + std::to_string(i) + " ('" + m.name + "')";
    if (m.name.empty()) throw std::invalid_argument(id + ": name is empty");
    if (!ModelSpec::IsSafeName(m.name)) {
      throw std::invalid_argument(id + ": name is not allowed (" + ModelSpec::kSafeNameRule + ")");
    }
    if (!names.insert(m.name).second) throw std::invalid_argument(id + ": name repeats");
    for (int k = 0; k < 3; ++k) {
      if (!(m.size_m[k] > 0) || !std::isfinite(m.size_m[k])) {
        std::ostringstream os;
        os << id << ": size[" << k << "] = " << m.size_m[k] << " m, must be > 0";
        throw std::invalid_argument(os.str());
      }
    }
    internal::CheckPrior(id, m.prior);
    sum += m.prior;
  }
  internal::CheckPriorSum(where, sum);
}

std::string ModelSet::Fingerprint() const {
  // FNV-1a (internal::Fnv1a64): stable across runs and machines, unlike std::hash.
  std::string bytes;
  for (const ModelSpec& m : models) {
    Append(bytes, m.name);
    for (int k = 0; k < 3; ++k) Append(bytes, m.size_m[k]);
    Append(bytes, m.prior);
    std::ifstream in(m.mesh_path, std::ios::binary);
    Append(bytes, std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  }
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0')
     << internal::Fnv1a64(bytes.data(), bytes.size());
  return os.str();
}

}  // namespace nbv
