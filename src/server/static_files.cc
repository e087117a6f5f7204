#include "sigel/server/static_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace sigel::server {

namespace fs = std::filesystem;

std::string_view ContentType(std::string_view path) {
  struct Type {
    std::string_view ext, type;
  };
  static constexpr Type kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".webp", "image/webp"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"},
      {".mp4", "video/mp4"},
  };
  for (const Type& t : kTypes) {
    if (path.size() >= t.ext.size() && path.substr(path.size() - t.ext.size()) == t.ext) return t.type;
  }
  return "application/octet-stream";
}

StaticFiles::StaticFiles(std::string root) : root_(std::move(root)) {}

bool StaticFiles::available() const { return fs::is_regular_file(fs::path(root_) / "index.html"); }

namespace {

StaticFiles::File NotFound(std::string_view path) {
  return {404, "text/plain; charset=utf-8", fmt::format("not found: {}\n", path)};
}

// a URL path made of plain segments only
bool SafePath(std::string_view path) {
  if (path.empty() || path.front() != '/') return false;
  if (path.find('\0') != std::string_view::npos || path.find('\\') != std::string_view::npos) return false;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string_view::npos) end = path.size();
    const std::string_view segment = path.substr(start, end - start);
    if (segment == "." || segment == "..") return false;
    if (segment.empty() && end != path.size()) return false;  // "//"
    start = end + 1;
  }
  return true;
}

}  // namespace

StaticFiles::File StaticFiles::Get(std::string_view url_path) const {
  if (!available()) {
    if (url_path != "/" && url_path != "/index.html") return NotFound(url_path);
    return {200, "text/html; charset=utf-8",
            fmt::format("<!doctype html><meta charset=utf-8><title>sigel dashboard</title>"
                        "<h1>sigel dashboard: the front end was not built</h1>"
                        "<p>No <code>index.html</code> in <code>{}</code>. Build it with "
                        "<code>cmake --build --preset release --target sigel_web</code> (needs nodejs and npm), "
                        "or point <code>sigel serve --web DIR</code> at a built front end. "
                        "The JSON API under <a href=\"/api/experiments\">/api/</a> works without it.</p>\n",
                        root_)};
  }
  if (!SafePath(url_path)) return NotFound(url_path);
  std::string relative(url_path.substr(1));
  if (relative.empty()) relative = "index.html";
  const fs::path root = fs::weakly_canonical(root_);
  const fs::path file = fs::weakly_canonical(root / relative);
  // inside the root after every symbolic link is resolved
  const std::string r = root.string(), f = file.string();
  if (f.size() <= r.size() || f.compare(0, r.size(), r) != 0 || f[r.size()] != '/') return NotFound(url_path);
  if (!fs::is_regular_file(file)) return NotFound(url_path);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  return {200, std::string(ContentType(file.string())), body.str()};
}

}  // namespace sigel::server
