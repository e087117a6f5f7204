// The text form of programs: one instruction per line, `OP a,b` / `OP a` / `NOP`, case-insensitive,
// `#` starts a comment, blank lines ignored. SIGEL 1.3's own lines (`SUB 28805,-11782`) are valid.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sigel/vm/program.h"

namespace sigel::vm {

// --- parse ------------------------------------------------------------------

// throws ParseError ("SOURCE:LINE:COLUMN: message") on the first malformed line
Program ParseProgram(std::string_view text, const std::string& source = "<program>");

// reads and parses a file; throws InputError if it cannot be read
Program LoadProgramFile(const std::string& path);

// --- print ------------------------------------------------------------------

// one line: "ADD 3,-7", "MOVE 5", "NOP"
std::string FormatInstruction(const Instruction& ins);

// one line per instruction, each ending in '\n'; ParseProgram(FormatProgram(p)) == p
std::string FormatProgram(const Program& program);

// as FormatProgram, with each line whose `effective` flag is false commented out as an intron
std::string FormatProgramMarked(const Program& program, const std::vector<bool>& effective);

}  // namespace sigel::vm
