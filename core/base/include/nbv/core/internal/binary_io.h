#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace nbv::internal {

/// Little helpers for the model database's binary format (native little-endian, as on
/// every machine the testbed targets). Reads throw std::runtime_error naming `what`.
template <typename T>
void WritePod(std::ostream& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T ReadPod(std::istream& in, const std::string& what) {
  static_assert(std::is_trivially_copyable_v<T>);
  T value{};
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in || in.gcount() != static_cast<std::streamsize>(sizeof(T))) {
    throw std::runtime_error(what + ": truncated (unexpected end of data)");
  }
  return value;
}

inline void WriteString(std::ostream& out, const std::string& s) {
  WritePod<std::uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

inline std::string ReadString(std::istream& in, const std::string& what,
                              std::uint64_t max_size = 1 << 20) {
  const auto n = ReadPod<std::uint64_t>(in, what);
  if (n > max_size) throw std::runtime_error(what + ": corrupt (string length " + std::to_string(n) + ")");
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (!in) throw std::runtime_error(what + ": truncated (unexpected end of data)");
  return s;
}

/// The bytes left in a seekable stream (a count read from it must fit in them before it
/// is allocated); the largest value when the stream cannot tell.
inline std::uint64_t RemainingBytes(std::istream& in) {
  const std::streamoff here = in.tellg();
  if (here < 0) return UINT64_MAX;
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(here);
  return end < here ? 0 : static_cast<std::uint64_t>(end - here);
}

/// FNV-1a 64-bit over a byte range.
inline std::uint64_t Fnv1a64(const char* data, size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace nbv::internal
