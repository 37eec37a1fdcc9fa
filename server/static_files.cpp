#include "server/static_files.hpp"

#include <httplib.h>

#include <cstdint>
#include <fstream>
#include <sstream>

namespace scole::server {

namespace fs = std::filesystem;

StaticFiles::StaticFiles(const std::string& root) {
  std::error_code ec;
  if (root.empty() || !fs::is_directory(root, ec)) return;
  root_ = fs::canonical(root, ec);
  if (ec) root_.clear();
}

std::string mime_type_for(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".gif") return "image/gif";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".webp") return "image/webp";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".woff") return "font/woff";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  if (ext == ".wasm") return "application/wasm";
  return "application/octet-stream";
}

namespace {
// Resolves a URL path to a regular file inside root, or returns an empty path.
fs::path resolve(const fs::path& root, const std::string& url_path) {
  if (root.empty() || url_path.empty() || url_path[0] != '/') return {};
  if (url_path.find('\0') != std::string::npos || url_path.find('\\') != std::string::npos) return {};
  fs::path rel;
  std::stringstream parts(url_path.substr(1));
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty() || part == ".") continue;
    if (part == ".." || part[0] == '.') return {};
    rel /= part;
  }
  std::error_code ec;
  fs::path target = root / rel;
  if (fs::is_directory(target, ec)) target /= "index.html";
  const fs::path real = fs::canonical(target, ec);
  if (ec || !fs::is_regular_file(real, ec)) return {};
  const std::string root_s = root.string() + "/";
  if (real.string().compare(0, root_s.size(), root_s) != 0) return {};
  return real;
}

constexpr std::uintmax_t kBrotliLimit = 256 * 1024;
}  // namespace

bool StaticFiles::serve(const httplib::Request& req, httplib::Response& res) const {
  const fs::path real = resolve(root_, req.path);
  if (real.empty()) return false;
  std::error_code ec;
  const auto size = fs::file_size(real, ec);
  const auto mtime = fs::last_write_time(real, ec).time_since_epoch().count();
  std::ostringstream tag;  // (an ostringstream: GCC 12 warns falsely on chained string +)
  tag << '"' << size << '-' << mtime << '"';
  const std::string etag = tag.str();
  if (req.get_header_value("If-None-Match") == etag) {
    res.status = 304;
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", "no-cache");
    return true;
  }
  // cpp-httplib 0.11 compresses every response with brotli when the client offers it, at a
  // quality that takes seconds on multi-megabyte bundles (plotly: 8-16 s vs 0.3 s with gzip).
  // The request is the library's to own, but its Accept-Encoding is only read for this choice.
  if (size > kBrotliLimit && req.get_header_value("Accept-Encoding").find("br") != std::string::npos) {
    auto& headers = const_cast<httplib::Request&>(req).headers;
    headers.erase("Accept-Encoding");
    headers.emplace("Accept-Encoding", "gzip");
  }
  if (!serve(req.path, res)) return false;
  res.set_header("ETag", etag);
  return true;
}

bool StaticFiles::serve(const std::string& url_path, httplib::Response& res) const {
  if (root_.empty() || url_path.empty() || url_path[0] != '/') return false;
  // Reject traversal and oddities before touching the file system.
  if (url_path.find('\0') != std::string::npos || url_path.find('\\') != std::string::npos) return false;
  fs::path rel;
  std::stringstream parts(url_path.substr(1));
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty() || part == ".") continue;
    if (part == ".." || part[0] == '.') return false;  // no parent, no hidden files
    rel /= part;
  }
  std::error_code ec;
  fs::path target = root_ / rel;
  if (fs::is_directory(target, ec)) target /= "index.html";
  const fs::path real = fs::canonical(target, ec);
  if (ec || !fs::is_regular_file(real, ec)) return false;
  // The resolved file (after symlinks) must still be inside the root.
  const std::string root_s = root_.string() + "/";
  if (real.string().compare(0, root_s.size(), root_s) != 0) return false;
  std::ifstream in(real, std::ios::binary);
  if (!in) return false;
  std::ostringstream body;
  body << in.rdbuf();
  res.status = 200;
  res.set_content(body.str(), mime_type_for(real).c_str());
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Content-Type-Options", "nosniff");
  return true;
}

}  // namespace scole::server
