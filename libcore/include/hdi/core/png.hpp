#pragma once
/// \file A minimal PNG writer for pictures embedded in SVG files: 8-bit indexed colour, no interlace, filter 0,
/// zlib stream of stored (uncompressed) deflate blocks (RFC 1950, 1951, PNG spec 2nd ed.), with the CRC-32 and
/// Adler-32 checksums implemented here (no zlib dependency). Size: width * height + height bytes plus ~1 kB.
#include <array>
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

/// CRC-32 (ISO 3309, polynomial 0xEDB88320 reflected), as PNG chunks use it.
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);
/// Adler-32 (RFC 1950), the zlib stream checksum.
std::uint32_t adler32(std::span<const std::uint8_t> data, std::uint32_t adler = 1);
/// A zlib stream holding `data` in stored deflate blocks (no compression).
std::vector<std::uint8_t> zlib_stored(std::span<const std::uint8_t> data);
/// An indexed-colour PNG: `index` holds width * height palette indices, row by row from the top;
/// the palette has 1 to 256 entries. Throws ConfigError on inconsistent sizes or indices.
std::vector<std::uint8_t> encode_png_indexed(std::size_t width, std::size_t height,
                                             std::span<const std::uint8_t> index, std::span<const Rgb> palette);
/// Base64 (RFC 4648, with padding), for data: URIs.
std::string base64(std::span<const std::uint8_t> data);

}  // namespace hdi::core
