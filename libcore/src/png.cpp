#include "hdi/core/png.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>
#include <png.h>

#include "hdi/core/error.hpp"

namespace hdi::core {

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
  std::vector<std::uint8_t> colormap;
  colormap.reserve(3 * palette.size());
  for (const auto& c : palette) colormap.insert(colormap.end(), {c.r, c.g, c.b});

  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB_COLORMAP;  // one byte per pixel: an index into an RGB colour map
  image.colormap_entries = static_cast<png_uint_32>(palette.size());
  const auto stride = static_cast<png_int_32>(width);
  // First call: the size the PNG needs (an upper bound); second: the PNG itself.
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, index.data(), stride, colormap.data())) {
    const std::string why = image.message;
    png_image_free(&image);
    throw Error("png: libpng refused the image: " + why);
  }
  std::vector<std::uint8_t> out(size);
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, index.data(), stride, colormap.data())) {
    const std::string why = image.message;
    png_image_free(&image);
    throw Error("png: libpng refused the image: " + why);
  }
  out.resize(size);
  return out;
}

std::string base64(std::span<const std::uint8_t> d) {
  if (d.empty()) return {};
  // EVP_EncodeBlock takes an int length: a picture of up to 1.5 GB per call; ours are a few hundred kB
  if (d.size() > 0x5FFFFFFF) throw ConfigError(fmt::format("base64: {} bytes is too many for one call", d.size()));
  std::string s((d.size() + 2) / 3 * 4 + 1, '\0');  // OpenSSL writes a terminating NUL
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(s.data()), d.data(), static_cast<int>(d.size()));
  s.resize(static_cast<std::size_t>(n));
  return s;
}

}  // namespace hdi::core
