#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "hdi/core/digest.hpp"
#include "hdi/core/error.hpp"
#include "temp_folder.hpp"

using namespace hdi::core;

TEST_CASE("sha256 reproduces the FIPS 180-2 example digests", "[core][digest]") {
  // FIPS 180-2, appendix B.1 to B.3, and the digest of the empty message (NIST's SHA example values)
  CHECK(sha256_hex(std::string_view("abc")) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex(std::string_view("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")) ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string_view("")) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("a file's sha256 is its contents' digest, also across the reader's blocks", "[core][digest]") {
  const auto dir = hdi::test::temp_folder("digest");
  {
    std::ofstream(dir / "million_a", std::ios::binary) << std::string(1000000, 'a');
  }
  CHECK(sha256_file(dir / "million_a") == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // 2.5 blocks of 1 MiB: the file read in pieces gives the digest of the whole
  std::string big(5 << 19, '\0');
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = static_cast<char>((k * 2654435761u) >> 13);
  {
    std::ofstream(dir / "big", std::ios::binary) << big;
  }
  CHECK(sha256_file(dir / "big") == sha256_hex(big));
  CHECK_THROWS_AS(sha256_file(dir / "missing"), hdi::InputError);
}
