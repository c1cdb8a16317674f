// Little helpers for the on-disk cache's binary payloads: plain values and vectors of trivially
// copyable elements, with a length prefix, and reads that fail loudly on a short stream.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace isoring::engine::binary {

template <class T>
void write(std::ostream& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
T read(std::istream& in) {
  static_assert(std::is_trivially_copyable_v<T>);
  T value;
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) throw std::runtime_error("truncated cache entry");
  return value;
}

template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write<std::uint64_t>(out, v.size());
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

// `max_elements` guards against a corrupt length asking for gigabytes.
template <class T>
std::vector<T> read_vector(std::istream& in, std::uint64_t max_elements) {
  const auto n = read<std::uint64_t>(in);
  if (n > max_elements) throw std::runtime_error("corrupt cache entry: a length of " + std::to_string(n));
  std::vector<T> v(n);
  if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::runtime_error("truncated cache entry");
  return v;
}

inline void write_string(std::ostream& out, const std::string& s) {
  write<std::uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

inline std::string read_string(std::istream& in, std::uint64_t max_bytes) {
  const auto n = read<std::uint64_t>(in);
  if (n > max_bytes) throw std::runtime_error("corrupt cache entry: a string of " + std::to_string(n) + " bytes");
  std::string s(n, '\0');
  if (!in.read(s.data(), static_cast<std::streamsize>(n))) throw std::runtime_error("truncated cache entry");
  return s;
}

}  // namespace isoring::engine::binary
