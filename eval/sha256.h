// SHA-256 of files and streams, streamed in blocks (a thin wrapper over OpenSSL's libcrypto EVP
// digest API, which stays out of this header).
#pragma once

#include <istream>
#include <string>
#include <string_view>

namespace posebench {

// Lowercase hexadecimal digest (64 characters). Throws InputError naming `source` when the
// stream fails while reading.
std::string Sha256Hex(std::istream& in, const std::string& source);
// Throws InputError naming the path when the file cannot be opened or read.
std::string Sha256HexOfFile(const std::string& path);
std::string Sha256HexOfString(std::string_view bytes);

}  // namespace posebench
