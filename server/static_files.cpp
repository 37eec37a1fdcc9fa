#include "server/static_files.hpp"

#include <httplib.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "server/gzip.hpp"
#include "server/http_front.hpp"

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

const std::vector<std::string>& StaticFiles::dashboard_entries() {
  static const std::vector<std::string> entries = {"index.html", "css", "js", "img", "vendor", "favicon.ico"};
  return entries;
}

// Resolves a URL path to a regular dashboard file inside root, or returns an empty path.
fs::path StaticFiles::resolve(const std::string& url_path) const {
  if (root_.empty() || url_path.empty() || url_path[0] != '/') return {};
  if (url_path.find('\0') != std::string::npos || url_path.find('\\') != std::string::npos) return {};
  fs::path rel;
  std::stringstream parts(url_path.substr(1));
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty() || part == ".") continue;
    if (part == ".." || part[0] == '.') return {};  // no parent, no hidden files
    rel /= part;
  }
  if (!rel.empty()) {
    const auto& entries = dashboard_entries();
    if (std::find(entries.begin(), entries.end(), rel.begin()->string()) == entries.end()) return {};
  }
  std::error_code ec;
  fs::path target = root_ / rel;
  if (fs::is_directory(target, ec)) target /= "index.html";
  const fs::path real = fs::canonical(target, ec);
  if (ec || !fs::is_regular_file(real, ec)) return {};
  // The resolved file (after symlinks) must still be inside the root.
  const std::string root_s = root_.string() + "/";
  if (real.string().compare(0, root_s.size(), root_s) != 0) return {};
  return real;
}

std::shared_ptr<const StaticFiles::Cached> StaticFiles::load(const fs::path& real) const {
  std::error_code ec;
  const auto size = fs::file_size(real, ec);
  if (ec) return nullptr;
  const auto mtime = fs::last_write_time(real, ec).time_since_epoch().count();
  std::ostringstream tag;  // (an ostringstream: GCC 12 warns falsely on chained string +)
  tag << '"' << size << '-' << mtime << '"';
  const std::string etag = tag.str();
  {
    std::lock_guard lock(mutex_);
    auto it = cache_.find(real.string());
    if (it != cache_.end() && it->second->etag == etag) return it->second;
  }
  std::ifstream in(real, std::ios::binary);
  if (!in) return nullptr;
  std::ostringstream body;
  body << in.rdbuf();
  auto c = std::make_shared<Cached>();
  c->etag = etag;
  c->mime = mime_type_for(real);
  c->body = std::make_shared<const std::string>(body.str());
  if (c->body->size() >= 1024 && is_compressible(c->mime))
    c->gzip = std::make_shared<const std::string>(gzip_compress(*c->body, 6));
  std::lock_guard lock(mutex_);
  cache_[real.string()] = c;
  return c;
}

bool StaticFiles::serve(const httplib::Request& req, httplib::Response& res) const {
  const fs::path real = resolve(req.path);
  if (real.empty()) return false;
  const auto file = load(real);
  if (!file) return false;
  res.set_header("ETag", file->etag);
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Content-Type-Options", "nosniff");
  if (file->gzip) res.set_header("Vary", "Accept-Encoding");
  if (req.get_header_value("If-None-Match") == file->etag) {
    res.status = 304;
    return true;
  }
  // The status stays unset: httplib makes it 200, or 206 for a (single) Range.
  if (file->gzip && !req.has_header("Range") && accepts_gzip(req.get_header_value(kAcceptEncodingHeader))) {
    res.set_content(*file->gzip, file->mime.c_str());
    res.set_header("Content-Encoding", "gzip");
  } else {
    res.set_content(*file->body, file->mime.c_str());
  }
  return true;
}

}  // namespace scole::server
