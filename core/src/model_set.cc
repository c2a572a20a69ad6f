#include "nbv/core/model_set.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace nbv {
namespace {

// FNV-1a, 64 bit: stable across runs and machines (std::hash is not).
class Fnv1a {
 public:
  void Add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      hash_ ^= p[i];
      hash_ *= 1099511628211ull;
    }
  }
  void Add(const std::string& s) { Add(s.data(), s.size() + 1); }
  void Add(double d) {
    std::ostringstream os;
    os << std::setprecision(17) << d;
    Add(os.str());
  }
  std::string Hex() const {
    std::ostringstream os;
    os << std::hex << std::setw(16) << std::setfill('0') << hash_;
    return os.str();
  }

 private:
  std::uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace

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
    if (!names.insert(m.name).second) throw std::invalid_argument(id + ": name repeats");
    for (int k = 0; k < 3; ++k) {
      if (!(m.size_m[k] > 0) || !std::isfinite(m.size_m[k])) {
        std::ostringstream os;
        os << id << ": size[" << k << "] = " << m.size_m[k] << " m, must be > 0";
        throw std::invalid_argument(os.str());
      }
    }
    if (!(m.prior >= 0) || !std::isfinite(m.prior)) {
      std::ostringstream os;
      os << id << ": prior = " << m.prior << ", must be >= 0";
      throw std::invalid_argument(os.str());
    }
    sum += m.prior;
  }
  if (std::abs(sum - 1.0) > 1e-6) {
    std::ostringstream os;
    os << std::setprecision(10) << where << ": priors sum to " << sum
       << ", must sum to 1 (within 1e-6)";
    throw std::invalid_argument(os.str());
  }
}

std::string ModelSet::Fingerprint() const {
  Fnv1a h;
  for (const ModelSpec& m : models) {
    h.Add(m.name);
    for (int k = 0; k < 3; ++k) h.Add(m.size_m[k]);
    h.Add(m.prior);
    std::ifstream in(m.mesh_path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    h.Add(bytes);
  }
  return h.Hex();
}

}  // namespace nbv
