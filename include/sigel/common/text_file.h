// Whole text files, read and written in one place, and the one rule for every file sigel writes.
// A write goes to a temporary file beside the target and is renamed over it, so a reader never
// sees half a file and a failed write leaves the old one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace sigel {

// --- inputs ------------------------------------------------------------------

// the largest file sigel reads as text (experiments, programs, models)
inline constexpr std::uintmax_t kMaxTextFileBytes = 256ull << 20;

// an input must be a regular file of at most `max_bytes` (a directory, device, FIFO or socket
// would hang or read nonsense): else InputError "PATH: is a directory, not a WHAT file"
void CheckInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes = kMaxTextFileBytes);

// CheckInputFile, then the whole file; InputError naming the path if it cannot be read
std::string ReadTextFile(const std::string& path, std::string_view what = "text");

// --- outputs -----------------------------------------------------------------

// the file a write to `path` reaches: absolute, with its links followed (a link's target is
// written, the link kept)
std::filesystem::path ResolveOutputPath(const std::string& path);

// The rule for every file written at a user's request (--out, --binary, --trajectory), checked
// on the file its links lead to: it is no directory, device, FIFO or socket, no SQLite database
// and no store's file (sigel.db and its -wal, -shm and -journal, sigel.lock; beside a sigel.db the
// folder's experiment.toml, experiment.resolved and source.toml). Else InputError
// "PATH: is a database or a store's file; sigel writes no output over it"; `what` names the
// output where a directory was given ("give a file name for WHAT").
void CheckOutputPath(const std::string& path, std::string_view what = "the output");

// a new empty file of sigel's own beside `target` (".NAME.PID.N.tmp"), for a writer that fills it
// and renames it over the target (a video through ffmpeg); InputError naming `shown` if the folder
// takes none
std::filesystem::path CreateTemporaryBeside(const std::filesystem::path& target, const std::string& shown);

// writes `text` to the file `path` leads to (links followed) through a temporary file renamed
// over it. Throws InputError naming the path if it cannot be written, if it is a directory or no
// regular file, a SQLite database or a store's database or lock, or a link into a store's files.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace sigel
