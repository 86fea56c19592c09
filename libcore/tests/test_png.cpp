#include <catch2/catch.hpp>
#include <png.h>

#include <cstdint>
#include <string>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/png.hpp"

using namespace hdi::core;

namespace {
std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }
// Decodes a PNG to RGB, row by row from the top, with libpng's reader.
std::vector<std::uint8_t> decode_rgb(const std::vector<std::uint8_t>& png, std::size_t& width, std::size_t& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_memory(&image, png.data(), png.size()) != 0);
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  REQUIRE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr) != 0);
  width = image.width, height = image.height;
  return rgb;
}
}  // namespace

TEST_CASE("base64 reproduces the RFC 4648 test vectors", "[core][png]") {
  CHECK(base64(bytes("")) == "");
  CHECK(base64(bytes("f")) == "Zg==");
  CHECK(base64(bytes("fo")) == "Zm8=");
  CHECK(base64(bytes("foo")) == "Zm9v");
  CHECK(base64(bytes("foob")) == "Zm9vYg==");
  CHECK(base64(bytes("fooba")) == "Zm9vYmE=");
  CHECK(base64(bytes("foobar")) == "Zm9vYmFy");
  // long input: one line, no line breaks (a data: URI), 4 characters per 3 bytes
  CHECK(base64(std::vector<std::uint8_t>(3000, 0xFF)) == std::string(4000, '/'));
}

TEST_CASE("an indexed png decodes to its palette colours row by row from the top", "[core][png]") {
  const std::vector<Rgb> palette{{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  const std::vector<std::uint8_t> index{0, 1, 2, 2, 1, 0};  // 3 x 2
  const auto png = encode_png_indexed(3, 2, index, palette);
  REQUIRE(png.size() > 8);
  CHECK(std::vector<std::uint8_t>(png.begin(), png.begin() + 8) ==
        std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'});
  std::size_t w = 0, h = 0;
  const auto rgb = decode_rgb(png, w, h);
  CHECK(w == 3);
  CHECK(h == 2);
  std::vector<std::uint8_t> expected;
  for (auto i : index) expected.insert(expected.end(), {palette[i].r, palette[i].g, palette[i].b});
  CHECK(rgb == expected);
  CHECK_THROWS_AS(encode_png_indexed(3, 2, index, std::vector<Rgb>(2)), hdi::ConfigError);  // index 2 too big
  CHECK_THROWS_AS(encode_png_indexed(4, 2, index, palette), hdi::ConfigError);
  CHECK_THROWS_AS(encode_png_indexed(3, 2, index, {}), hdi::ConfigError);
}

TEST_CASE("a smooth 256-colour picture is compressed and decodes exactly", "[core][png]") {
  // 400 x 300 pixels of a ramp with 256 palette entries: the raw indices are 120000 bytes; deflate stores a
  // repeating ramp in a small fraction of that (a stored stream would need 120300 bytes and more)
  const std::size_t W = 400, H = 300;
  std::vector<Rgb> palette(256);
  for (int k = 0; k < 256; ++k)
    palette[static_cast<std::size_t>(k)] = {static_cast<std::uint8_t>(k), static_cast<std::uint8_t>(255 - k), 128};
  std::vector<std::uint8_t> index(W * H);
  for (std::size_t j = 0; j < H; ++j)
    for (std::size_t i = 0; i < W; ++i) index[i + W * j] = static_cast<std::uint8_t>((i + j) * 255 / (W + H));
  const auto png = encode_png_indexed(W, H, index, palette);
  CHECK(png.size() < W * H / 10);
  std::size_t w = 0, h = 0;
  const auto rgb = decode_rgb(png, w, h);
  REQUIRE(w == W);
  REQUIRE(h == H);
  bool same = true;
  for (std::size_t k = 0; k < W * H; ++k) {
    const auto& c = palette[index[k]];
    same = same && rgb[3 * k] == c.r && rgb[3 * k + 1] == c.g && rgb[3 * k + 2] == c.b;
  }
  CHECK(same);
}
