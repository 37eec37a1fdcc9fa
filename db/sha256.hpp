#pragma once
// SHA-256 (FIPS 180-4), used for the content hash of normalized job specs.
#include <string>
#include <string_view>

namespace scole::db {
// Lower-case hex digest of the bytes of `data`.
std::string sha256_hex(std::string_view data);
}  // namespace scole::db
