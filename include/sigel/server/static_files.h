// The front end's built files (index.html, assets/...) served from one folder: GET only, no
// directory listing, nothing outside the folder (no "..", no symbolic link out of it).
#pragma once

#include <string>
#include <string_view>

namespace sigel::server {

// by file extension; "application/octet-stream" when unknown
std::string_view ContentType(std::string_view path);

class StaticFiles {
 public:
  explicit StaticFiles(std::string root);

  struct File {
    int status = 200;
    std::string content_type;
    std::string body;
  };

  // the folder holds index.html
  bool available() const;
  const std::string& root() const { return root_; }
  // the file at a URL path ("/" = index.html); 404 for anything missing or outside; a plain page
  // saying so when the front end was not built
  File Get(std::string_view url_path) const;

 private:
  std::string root_;
};

}  // namespace sigel::server
