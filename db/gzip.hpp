#pragma once
// gzip (RFC 1952) with zlib: results are stored compressed once, at finish time, and sent
// as they are to clients that accept gzip.
#include <string>
#include <string_view>

namespace scole::db {

// level 1 (fast) .. 9 (small); 6 is zlib's default. Throws std::runtime_error.
std::string gzip_compress(std::string_view data, int level);
// Throws std::runtime_error on anything but one complete gzip stream.
std::string gzip_decompress(std::string_view gz);

}  // namespace scole::db
