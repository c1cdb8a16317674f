// SHA-256 against the FIPS 180-4 examples, fed whole and in uneven pieces (across block boundaries).
#include "engine/sha256.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <string>

using isoring::engine::Sha256;
using isoring::engine::sha256_hex;

TEST_CASE("sha256: the standard's test vectors, whole and in pieces") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string two_blocks = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  CHECK(sha256_hex(two_blocks) == "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const std::string million(1000000, 'a');
  CHECK(sha256_hex(million) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  Sha256 pieces;
  for (size_t at = 0, step = 1; at < million.size(); at += step, step = step * 3 % 1000 + 1)
    pieces.update(million.data() + at, std::min(step, million.size() - at));
  CHECK(pieces.hex() == sha256_hex(million));
}
