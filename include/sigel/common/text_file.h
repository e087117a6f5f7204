// Whole text files, read and written in one place. A write goes to a temporary file beside the
// target and is renamed over it, so a reader never sees half a file and a failed write leaves
// the old one.
#pragma once

#include <string>

namespace sigel {

// throws InputError naming the path if it cannot be read
std::string ReadTextFile(const std::string& path);

// throws InputError naming the path if it cannot be written
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace sigel
