#pragma once
// gzip (RFC 1952) compression for response bodies, and the Accept-Encoding test. The HTTP front
// end keeps httplib from compressing (its brotli at default quality took 10 s on a 4 MB result),
// so handlers compress here, with gzip only.
#include <string>
#include <string_view>

namespace scole::server {

// level 1 (fast, for dynamic bodies) .. 9; throws std::runtime_error on a zlib failure.
std::string gzip_compress(std::string_view data, int level = 6);
// True if an Accept-Encoding value accepts gzip (a "gzip;q=0" refusal counts as no).
bool accepts_gzip(std::string_view accept_encoding);
// Content types worth compressing (text, JSON, JavaScript, SVG).
bool is_compressible(std::string_view content_type);

}  // namespace scole::server
