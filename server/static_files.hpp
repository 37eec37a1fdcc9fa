#pragma once
// Serving the dashboard at "/": only the dashboard's own files (index.html, css/, js/, img/,
// vendor/ of the web root; not package.json, README.md, tests, tools or node_modules), only
// regular files under the canonical root (no "..", no hidden files, no symlink escapes),
// index.html for folders, a small MIME table. /api/... never reaches this.
// Each file is read once per version (size + mtime, also its ETag) and kept in memory with
// its gzip form, so repeat loads cost neither disk reads nor compression.
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace httplib {
struct Request;
struct Response;
}

namespace scole::server {

class StaticFiles {
 public:
  explicit StaticFiles(const std::string& root);
  bool available() const { return !root_.empty(); }
  const std::filesystem::path& root() const { return root_; }
  // Fills `res` with the file for req.path ("/js/app.js"): 304 when If-None-Match matches the
  // ETag, the gzip form when the client accepts it. False if there is no such dashboard file.
  bool serve(const httplib::Request& req, httplib::Response& res) const;

  // The top-level entries of the web root that are the dashboard.
  static const std::vector<std::string>& dashboard_entries();

 private:
  struct Cached {
    std::string etag;
    std::string mime;
    std::shared_ptr<const std::string> body;
    std::shared_ptr<const std::string> gzip;  // empty when not worth compressing
  };
  std::filesystem::path resolve(const std::string& url_path) const;
  std::shared_ptr<const Cached> load(const std::filesystem::path& real) const;

  std::filesystem::path root_;  // canonical, empty if the folder is missing
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::string, std::shared_ptr<const Cached>> cache_;
};

std::string mime_type_for(const std::filesystem::path& p);

}  // namespace scole::server
