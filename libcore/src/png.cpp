#include "hdi/core/png.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hdi/core/error.hpp"

namespace hdi::core {

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::uint8_t b : data) crc = table[(crc ^ b) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

std::uint32_t adler32(std::span<const std::uint8_t> data, std::uint32_t adler) {
  constexpr std::uint32_t mod = 65521;
  std::uint32_t a = adler & 0xFFFFU, b = adler >> 16;
  std::size_t i = 0;
  while (i < data.size()) {
    const std::size_t end = std::min(data.size(), i + 5552);  // largest run without overflow (zlib's NMAX)
    for (; i < end; ++i) a += data[i], b += a;
    a %= mod, b %= mod;
  }
  return (b << 16) | a;
}

namespace {
void put32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
}
void chunk(std::vector<std::uint8_t>& out, const char* type, std::span<const std::uint8_t> body) {
  put32(out, static_cast<std::uint32_t>(body.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), body.begin(), body.end());
  put32(out, crc32(std::span<const std::uint8_t>(out.data() + start, out.size() - start)));
}
}  // namespace

std::vector<std::uint8_t> zlib_stored(std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> z;
  z.reserve(data.size() + data.size() / 65535 * 5 + 16);
  z.push_back(0x78), z.push_back(0x01);  // CM 8, window 32 K, FLEVEL 0; (0x78 << 8 | 0x01) % 31 == 0
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, data.size() - pos);
    const bool last = pos + n == data.size();
    z.push_back(last ? 1 : 0);  // BFINAL, BTYPE 00 (stored)
    const auto len = static_cast<std::uint16_t>(n), nlen = static_cast<std::uint16_t>(~len);
    z.push_back(static_cast<std::uint8_t>(len & 0xFF)), z.push_back(static_cast<std::uint8_t>(len >> 8));
    z.push_back(static_cast<std::uint8_t>(nlen & 0xFF)), z.push_back(static_cast<std::uint8_t>(nlen >> 8));
    z.insert(z.end(), data.begin() + static_cast<std::ptrdiff_t>(pos), data.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  } while (pos < data.size());
  put32(z, adler32(data));
  return z;
}

std::vector<std::uint8_t> encode_png_indexed(std::size_t width, std::size_t height, std::span<const std::uint8_t> index,
                                             std::span<const Rgb> palette) {
  if (width == 0 || height == 0 || width > 0x7FFFFFFF || height > 0x7FFFFFFF)
    throw ConfigError(fmt::format("png: size {} x {} must be positive and below 2^31", width, height));
  if (index.size() != width * height)
    throw ConfigError(fmt::format("png: {} indices for a {} x {} image", index.size(), width, height));
  if (palette.empty() || palette.size() > 256)
    throw ConfigError(fmt::format("png: the palette has {} entries, expected 1 to 256", palette.size()));
  for (std::uint8_t i : index)
    if (i >= palette.size()) throw ConfigError(fmt::format("png: index {} beyond the palette ({})", i, palette.size()));
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 3, 0, 0, 0});  // bit depth 8, colour type 3 (indexed), deflate, filter 0, no interlace
  chunk(out, "IHDR", ihdr);
  std::vector<std::uint8_t> plte;
  for (const auto& c : palette) plte.insert(plte.end(), {c.r, c.g, c.b});
  chunk(out, "PLTE", plte);
  std::vector<std::uint8_t> raw;
  raw.reserve((width + 1) * height);
  for (std::size_t j = 0; j < height; ++j) {
    raw.push_back(0);  // filter type None
    raw.insert(raw.end(), index.begin() + static_cast<std::ptrdiff_t>(j * width),
               index.begin() + static_cast<std::ptrdiff_t>((j + 1) * width));
  }
  chunk(out, "IDAT", zlib_stored(raw));
  chunk(out, "IEND", {});
  return out;
}

std::string base64(std::span<const std::uint8_t> d) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  s.reserve((d.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= d.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{d[i]} << 16) | (std::uint32_t{d[i + 1]} << 8) | d[i + 2];
    s += abc[(v >> 18) & 63], s += abc[(v >> 12) & 63], s += abc[(v >> 6) & 63], s += abc[v & 63];
  }
  if (i + 1 == d.size()) {
    const std::uint32_t v = std::uint32_t{d[i]} << 16;
    s += abc[(v >> 18) & 63], s += abc[(v >> 12) & 63], s += "==";
  } else if (i + 2 == d.size()) {
    const std::uint32_t v = (std::uint32_t{d[i]} << 16) | (std::uint32_t{d[i + 1]} << 8);
    s += abc[(v >> 18) & 63], s += abc[(v >> 12) & 63], s += abc[(v >> 6) & 63], s += '=';
  }
  return s;
}

}  // namespace hdi::core
