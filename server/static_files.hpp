#pragma once
// Serving web/ at "/": only regular files under the canonical web root (no "..", no symlink
// escapes), index.html for folders, a small MIME table. /api/... never reaches this.
#include <filesystem>
#include <string>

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
  // Fills `res` with the file for a URL path ("/js/app.js"); false if there is none.
  bool serve(const std::string& url_path, httplib::Response& res) const;
  // As above for a request: answers 304 when If-None-Match matches the file's ETag, and keeps
  // large files to gzip (see the .cpp).
  bool serve(const httplib::Request& req, httplib::Response& res) const;

 private:
  std::filesystem::path root_;  // canonical, empty if the folder is missing
};

std::string mime_type_for(const std::filesystem::path& p);

}  // namespace scole::server
