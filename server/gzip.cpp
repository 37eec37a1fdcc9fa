#include "server/gzip.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

namespace scole::server {

// Whether an Accept-Encoding value admits gzip: "gzip" (or "x-gzip") with q > 0, or, when
// gzip is not named, "*" with q > 0 (RFC 9110, 12.5.3). Case-insensitive.
bool accepts_gzip(std::string_view accept_encoding_view) {
  const std::string accept_encoding(accept_encoding_view);
  double gzip_q = -1, any_q = -1;
  std::stringstream items(accept_encoding);
  std::string item;
  while (std::getline(items, item, ',')) {
    for (auto& ch : item) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    std::stringstream parts(item);
    std::string name, param;
    std::getline(parts, name, ';');
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    double q = 1;
    while (std::getline(parts, param, ';')) {
      param.erase(0, param.find_first_not_of(" \t"));
      if (param.rfind("q=", 0) != 0) continue;
      char* end = nullptr;
      q = std::strtod(param.c_str() + 2, &end);
      if (end == param.c_str() + 2) q = 0;  // an unreadable weight admits nothing
    }
    if (name == "gzip" || name == "x-gzip") gzip_q = std::max(gzip_q, q);
    else if (name == "*") any_q = std::max(any_q, q);
  }
  return gzip_q >= 0 ? gzip_q > 0 : any_q > 0;
}

bool is_compressible(std::string_view ct) {
  return ct.rfind("text/", 0) == 0 || ct.find("json") != std::string_view::npos ||
         ct.find("javascript") != std::string_view::npos || ct.find("svg") != std::string_view::npos;
}

}  // namespace scole::server
