#include "sigel/common/text_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel {

void CheckInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  const char* a = std::string_view("aeiou").find(what.empty() ? 'x' : what[0]) != std::string_view::npos ? "an" : "a";
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw InputError(fmt::format("{}: {} file not found", path, what));
  if (fs::is_directory(status)) throw InputError(fmt::format("{}: is a directory, not {} {} file", path, a, what));
  if (!fs::is_regular_file(status)) {
    throw InputError(
        fmt::format("{}: is not a regular file (a device, FIFO or socket), not {} {} file", path, a, what));
  }
  const std::uintmax_t size = fs::file_size(path, error);
  if (!error && size > max_bytes) {
    throw InputError(
        fmt::format("{}: {} bytes is too large for {} {} file (at most {} MiB)", path, size, a, what, max_bytes >> 20));
  }
}

std::string ReadTextFile(const std::string& path, std::string_view what) {
  CheckInputFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read: {}", path, std::strerror(errno)));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read error", path));
  return text.str();
}

void WriteTextFile(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (path.empty()) throw InputError("an output file name is empty");
  std::error_code kind_error;
  if (fs::is_directory(target, kind_error) || target.filename().empty() || target.filename() == "." ||
      target.filename() == "..") {
    throw InputError(fmt::format("{}: is a directory; give a file name", path));
  }
  {
    const std::string name = target.filename().string();
    char magic[16] = {};
    std::ifstream existing(path, std::ios::binary);
    const bool database = existing.read(magic, sizeof magic) && std::string_view(magic, 15) == "SQLite format 3";
    if (database || name == "sigel.lock" || name.ends_with(".db-wal") || name.ends_with(".db-shm")) {
      throw InputError(fmt::format("{}: is a database or a store's file; sigel writes no output over it", path));
    }
  }
  const fs::path temporary = target.parent_path() / fmt::format(".{}.{}.tmp", target.filename().string(), ::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw InputError(fmt::format("{}: write error", path));
    }
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    fs::remove(temporary, error);
    throw InputError(fmt::format("{}: cannot write: {}", path, error.message()));
  }
}

}  // namespace sigel
