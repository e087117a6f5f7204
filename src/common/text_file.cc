#include "sigel/common/text_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel {

namespace fs = std::filesystem;

void CheckInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes) {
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

namespace {

// as many links as Linux follows in one path
constexpr int kMaxLinks = 40;

// a store's own files, whatever folder they are in
bool IsStoreFileName(const std::string& name) {
  return name == "sigel.db" || name == "sigel.lock" || name.starts_with("sigel.db-") ||
         name.starts_with("sigel.db.new") || name.ends_with(".db-wal") || name.ends_with(".db-shm") ||
         name.ends_with(".db-journal");
}

// the files of an output folder beside its database
bool IsOutputFolderFile(const fs::path& target) {
  const std::string name = target.filename().string();
  std::error_code error;
  return (name == "experiment.toml" || name == "experiment.resolved" || name == "source.toml") &&
         fs::exists(target.parent_path() / "sigel.db", error);
}

bool StartsAsSqliteDatabase(const fs::path& regular_file) {
  std::array<char, 16> magic{};
  std::ifstream existing(regular_file, std::ios::binary);
  return existing.read(magic.data(), magic.size()) && std::string_view(magic.data(), 15) == "SQLite format 3";
}

InputError NoOutputOverStore(const std::string& path, const fs::path& target, bool link) {
  return InputError(fmt::format("{}: {}a database or a store's file; sigel writes no output over it", path,
                                link ? fmt::format("links to {}, ", target.string()) : "is "));
}

bool IsLink(const std::string& path) {
  std::error_code error;
  return fs::is_symlink(fs::symlink_status(path, error));
}

// what every write must pass: a regular file (or none yet) that is no database or store's file
void CheckWritable(const std::string& path, const fs::path& target, std::string_view what) {
  if (path.empty()) throw InputError("an output file name is empty");
  const fs::path given(path);
  std::error_code error;
  const fs::file_status status = fs::status(target, error);
  if (fs::is_directory(status) || given.filename().empty() || given.filename() == "." || given.filename() == "..") {
    throw InputError(fmt::format("{}: is a directory; give a file name for {}", path, what));
  }
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    throw InputError(
        fmt::format("{}: is not a regular file (a device, FIFO or socket); sigel writes {} only to a regular file",
                    path, what));
  }
  const bool link = IsLink(path);
  if (IsStoreFileName(given.filename().string()) || IsStoreFileName(target.filename().string()) ||
      (fs::is_regular_file(status) && StartsAsSqliteDatabase(target))) {
    throw NoOutputOverStore(path, target, link);
  }
}

// a new file of sigel's own beside `target`, open for writing (created with O_EXCL, so it is
// never someone else's file); its path in `temporary`
int OpenTemporaryBeside(const fs::path& target, const std::string& shown, fs::path& temporary) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    temporary = target.parent_path() /
                fmt::format(".{}.{}.{}.tmp", target.filename().string(), ::getpid(), counter.fetch_add(1));
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) throw InputError(fmt::format("{}: cannot write: {}", shown, std::strerror(errno)));
  }
  throw InputError(fmt::format("{}: cannot write: no free temporary name beside it", shown));
}

// all of `text` to fd, then to the disk; the error number, or 0
int WriteAll(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return ::fsync(fd) == 0 ? 0 : errno;
}

}  // namespace

fs::path ResolveOutputPath(const std::string& path) {
  std::error_code error;
  fs::path p = fs::absolute(path, error);
  for (int links = 0; links < kMaxLinks; ++links) {
    // the links of its folders, and its own where it exists
    p = fs::weakly_canonical(p, error);
    if (error) throw InputError(fmt::format("{}: cannot resolve its links: {}", path, error.message()));
    if (!fs::is_symlink(fs::symlink_status(p, error))) return p;
    // a link to nothing yet: the write creates its target
    const fs::path target = fs::read_symlink(p, error);
    if (error) throw InputError(fmt::format("{}: cannot read the link: {}", path, error.message()));
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  throw InputError(fmt::format("{}: more than {} links", path, kMaxLinks));
}

fs::path CreateTemporaryBeside(const fs::path& target, const std::string& shown) {
  fs::path temporary;
  ::close(OpenTemporaryBeside(target, shown, temporary));
  return temporary;
}

void CheckOutputPath(const std::string& path, std::string_view what) {
  if (path.empty()) throw InputError("an output file name is empty");
  const fs::path target = ResolveOutputPath(path);
  CheckWritable(path, target, what);
  if (IsOutputFolderFile(target)) throw NoOutputOverStore(path, target, IsLink(path));
}

void WriteTextFile(const std::string& path, const std::string& text) {
  if (path.empty()) throw InputError("an output file name is empty");
  const fs::path target = ResolveOutputPath(path);
  CheckWritable(path, target, "the output");
  // the store writes its own experiment.toml; a link must not lead a write there
  if (IsLink(path) && IsOutputFolderFile(target)) throw NoOutputOverStore(path, target, true);
  fs::path temporary;
  const int fd = OpenTemporaryBeside(target, path, temporary);
  const int write_error = WriteAll(fd, text);
  const int close_error = ::close(fd) == 0 ? 0 : errno;
  std::error_code error;
  if (write_error != 0 || close_error != 0) {
    fs::remove(temporary, error);
    const int failed = write_error != 0 ? write_error : close_error;
    throw InputError(fmt::format("{}: write error: {}", path, std::strerror(failed)));
  }
  fs::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw InputError(fmt::format("{}: cannot write: {}", path, error.message()));
  }
}

}  // namespace sigel
