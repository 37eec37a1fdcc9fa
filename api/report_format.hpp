#pragma once
// printf-style formatting of one number for the generated reports.
#include <cstdio>
#include <string>

namespace scole::api {

inline std::string fmt(const char* format, double v) {
  char b[256];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace scole::api
