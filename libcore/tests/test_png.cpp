#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/png.hpp"

using namespace hdi::core;

namespace {
std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }
std::uint32_t be32(const std::vector<std::uint8_t>& v, std::size_t at) {
  return (std::uint32_t{v[at]} << 24) | (std::uint32_t{v[at + 1]} << 16) | (std::uint32_t{v[at + 2]} << 8) | v[at + 3];
}
// Inflates a zlib stream of stored blocks (what zlib_stored writes), checking the header, LEN/NLEN and Adler-32.
std::vector<std::uint8_t> inflate_stored(const std::vector<std::uint8_t>& z) {
  REQUIRE(z.size() >= 6);
  REQUIRE(((z[0] << 8) | z[1]) % 31 == 0);
  REQUIRE((z[0] & 0x0F) == 8);
  std::vector<std::uint8_t> out;
  std::size_t p = 2;
  for (bool last = false; !last;) {
    last = z.at(p) & 1;
    REQUIRE(((z[p] >> 1) & 3) == 0);  // stored
    const unsigned len = z.at(p + 1) | (z.at(p + 2) << 8), nlen = z.at(p + 3) | (z.at(p + 4) << 8);
    REQUIRE((len ^ 0xFFFFu) == nlen);
    out.insert(out.end(), z.begin() + static_cast<std::ptrdiff_t>(p + 5), z.begin() + static_cast<std::ptrdiff_t>(p + 5 + len));
    p += 5 + len;
  }
  REQUIRE(p + 4 == z.size());
  CHECK(be32(z, p) == adler32(out));
  return out;
}
}  // namespace

TEST_CASE("crc32 and adler32 match their published check values", "[core][png]") {
  // CRC-32/ISO-HDLC check value of "123456789" (the CRC catalogue), Adler-32 of "Wikipedia" (the worked example of
  // the Wikipedia article on Adler-32)
  CHECK(crc32(bytes("123456789")) == 0xCBF43926u);
  CHECK(adler32(bytes("Wikipedia")) == 0x11E60398u);
  CHECK(crc32(bytes("")) == 0u);
  CHECK(adler32(bytes("")) == 1u);
  // incremental use gives the same as one call
  CHECK(crc32(bytes("6789"), crc32(bytes("12345"))) == 0xCBF43926u);
  // Adler-32 over more than zlib's NMAX run (5552 bytes of 0xFF) against the definition evaluated directly
  std::vector<std::uint8_t> ff(20000, 0xFF);
  std::uint64_t a = 1, b = 0;
  for (auto x : ff) a = (a + x) % 65521, b = (b + a) % 65521;
  CHECK(adler32(ff) == static_cast<std::uint32_t>((b << 16) | a));
}

TEST_CASE("base64 reproduces the RFC 4648 test vectors", "[core][png]") {
  CHECK(base64(bytes("")) == "");
  CHECK(base64(bytes("f")) == "Zg==");
  CHECK(base64(bytes("fo")) == "Zm8=");
  CHECK(base64(bytes("foo")) == "Zm9v");
  CHECK(base64(bytes("foob")) == "Zm9vYg==");
  CHECK(base64(bytes("fooba")) == "Zm9vYmE=");
  CHECK(base64(bytes("foobar")) == "Zm9vYmFy");
}

TEST_CASE("a stored zlib stream inflates back to its data over several blocks", "[core][png]") {
  std::vector<std::uint8_t> data(150000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>((i * 7919) >> 3);
  CHECK(inflate_stored(zlib_stored(data)) == data);  // 3 blocks of at most 65535 bytes
  CHECK(inflate_stored(zlib_stored({})).empty());
}

TEST_CASE("an indexed png has the signature and valid chunks and holds the indices row by row", "[core][png]") {
  const std::vector<Rgb> palette{{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  const std::vector<std::uint8_t> index{0, 1, 2, 2, 1, 0};  // 3 x 2
  const auto png = encode_png_indexed(3, 2, index, palette);
  REQUIRE(png.size() > 8);
  CHECK(std::vector<std::uint8_t>(png.begin(), png.begin() + 8) ==
        std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'});
  std::vector<std::string> types;
  std::vector<std::uint8_t> idat;
  for (std::size_t p = 8; p < png.size();) {
    const std::uint32_t len = be32(png, p);
    const std::string type(png.begin() + static_cast<std::ptrdiff_t>(p + 4), png.begin() + static_cast<std::ptrdiff_t>(p + 8));
    const std::vector<std::uint8_t> typed(png.begin() + static_cast<std::ptrdiff_t>(p + 4),
                                          png.begin() + static_cast<std::ptrdiff_t>(p + 8 + len));
    CHECK(be32(png, p + 8 + len) == crc32(typed));
    if (type == "IHDR") {
      CHECK(be32(png, p + 8) == 3);
      CHECK(be32(png, p + 12) == 2);
      CHECK(png[p + 16] == 8);  // bit depth
      CHECK(png[p + 17] == 3);  // indexed colour
    }
    if (type == "PLTE") CHECK(len == 9);
    if (type == "IDAT") idat.insert(idat.end(), typed.begin() + 4, typed.end());
    types.push_back(type);
    p += 12 + len;
  }
  CHECK(types == std::vector<std::string>{"IHDR", "PLTE", "IDAT", "IEND"});
  CHECK(inflate_stored(idat) == std::vector<std::uint8_t>{0, 0, 1, 2, 0, 2, 1, 0});  // filter byte 0 per row
  CHECK_THROWS_AS(encode_png_indexed(3, 2, index, std::vector<Rgb>(2)), hdi::ConfigError);  // index 2 too big
  CHECK_THROWS_AS(encode_png_indexed(4, 2, index, palette), hdi::ConfigError);
}
