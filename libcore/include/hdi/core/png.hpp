#pragma once
/// \file PNG pictures for SVG files: 8-bit indexed colour, compressed by libpng (zlib's deflate), and base64 for
/// data: URIs (OpenSSL's encoder). Only the palette and the indices are ours.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hdi::core {

/// One palette entry.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// An indexed-colour PNG (libpng's simplified writer, default deflate level): `index` holds width * height palette
/// indices, row by row from the top; the palette has 1 to 256 entries. Throws ConfigError on inconsistent sizes or
/// indices, Error when libpng refuses the image.
std::vector<std::uint8_t> encode_png_indexed(std::size_t width, std::size_t height,
                                             std::span<const std::uint8_t> index, std::span<const Rgb> palette);
/// Base64 (RFC 4648, with padding, no line breaks), for data: URIs.
std::string base64(std::span<const std::uint8_t> data);

}  // namespace hdi::core
