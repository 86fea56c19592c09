#pragma once
/// \file SHA-256 digests (FIPS 180-4) of bytes and of files, by OpenSSL's libcrypto, for the provenance of result
/// files: the digest of each input file says which inputs a result came from.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace hdi::core {

/// The SHA-256 of `data`, as 64 lower-case hexadecimal digits (as sha256sum prints it).
std::string sha256_hex(std::span<const std::uint8_t> data);
/// The SHA-256 of a text's bytes.
std::string sha256_hex(std::string_view text);
/// The SHA-256 of a file's contents, read in blocks. Throws InputError (naming the file) when it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace hdi::core
