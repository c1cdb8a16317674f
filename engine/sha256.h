// SHA-256 (FIPS 180-4), for content keys and the disk cache's checksums: a flipped bit anywhere in a
// mesh or a cache entry changes the digest, which a size or a modification time does not catch.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace isoring::engine {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t size);
  void update(std::string_view text) { update(text.data(), text.size()); }
  std::string hex();  // the digest as 64 lower-case hex digits; ends the hashing

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes hashed so far
};

std::string sha256_hex(std::string_view text);

}  // namespace isoring::engine
