#include "server/gzip.hpp"

#include <zlib.h>

#include <cctype>
#include <stdexcept>

namespace scole::server {

std::string gzip_compress(std::string_view data, int level) {
  z_stream z{};
  // windowBits 15 + 16: a gzip wrapper instead of zlib's.
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2 failed");
  std::string out;
  out.resize(deflateBound(&z, static_cast<uLong>(data.size())));
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate failed");
  return out;
}

bool accepts_gzip(std::string_view ae) {
  std::size_t pos = 0;
  while (pos < ae.size()) {
    auto comma = ae.find(',', pos);
    if (comma == std::string_view::npos) comma = ae.size();
    std::string_view item = ae.substr(pos, comma - pos);
    pos = comma + 1;
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    const auto semi = item.find(';');
    std::string_view name = item.substr(0, semi);
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    std::string lower;
    for (char ch : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower != "gzip" && lower != "*") continue;
    if (semi != std::string_view::npos) {
      const std::string_view params = item.substr(semi + 1);
      const auto q = params.find("q=");
      if (q != std::string_view::npos) {
        const std::string_view v = params.substr(q + 2);
        if (!v.empty() && v[0] == '0' && v.find_first_of("123456789") == std::string_view::npos) return false;
      }
    }
    return true;
  }
  return false;
}

bool is_compressible(std::string_view ct) {
  return ct.rfind("text/", 0) == 0 || ct.find("json") != std::string_view::npos ||
         ct.find("javascript") != std::string_view::npos || ct.find("svg") != std::string_view::npos;
}

}  // namespace scole::server
