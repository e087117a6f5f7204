// Whole text files, read and written in one place. A write goes to a temporary file beside the
// target and is renamed over it, so a reader never sees half a file and a failed write leaves
// the old one.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace sigel {

// the largest file sigel reads as text (experiments, programs, models)
inline constexpr std::uintmax_t kMaxTextFileBytes = 256ull << 20;

// an input must be a regular file of at most `max_bytes` (a directory, device, FIFO or socket
// would hang or read nonsense): else InputError "PATH: is a directory, not a WHAT file"
void CheckInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes = kMaxTextFileBytes);

// CheckInputFile, then the whole file; InputError naming the path if it cannot be read
std::string ReadTextFile(const std::string& path, std::string_view what = "text");

// throws InputError naming the path if it cannot be written, or if it is (a link to) a SQLite
// database or a store's lock: an output path mistyped onto an output folder's sigel.db must not
// destroy its results
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace sigel
