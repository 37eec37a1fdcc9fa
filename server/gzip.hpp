#pragma once
// Content coding of response bodies. The HTTP front end keeps httplib from compressing (its
// brotli at default quality took 10 s on a 4 MB result), so handlers compress, with gzip only
// (db/gzip.hpp: static files and stored results keep their gzip form; other bodies at level 1).
#include <string>
#include <string_view>

#include "db/gzip.hpp"

namespace scole::server {

using db::gzip_compress;
// Whether an Accept-Encoding value admits gzip (q-values and "*" honoured, RFC 9110 12.5.3).
bool accepts_gzip(std::string_view accept_encoding);
// Content types worth compressing (text, JSON, JavaScript, SVG).
bool is_compressible(std::string_view content_type);

}  // namespace scole::server
