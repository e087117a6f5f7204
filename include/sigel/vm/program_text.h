// The text form of programs: one instruction per line, `OP a,b` / `OP a` / `NOP`, case-insensitive,
// `#` starts a comment, blank lines ignored. SIGEL 1.3's own lines (`SUB 28805,-11782`) are valid.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sigel/common/error.h"
#include "sigel/vm/controller_def.h"
#include "sigel/vm/program.h"

namespace sigel::vm {

// --- parse ------------------------------------------------------------------

// throws ParseError ("SOURCE:LINE:COLUMN: message") on the first malformed line
Program ParseProgram(std::string_view text, const std::string& source = "<program>");

// reads and parses a file; throws InputError if it cannot be read
Program LoadProgramFile(const std::string& path);

// Program text as SIGEL 1.3 writes it too (pasted from an .exp, .ind or pool file): each
// `PROGRAM BEGIN{ ... }PROGRAM END;` block is one program and the text around them is skipped; a
// text without blocks is one program. Under `none` every line of a program is read as
// ParseProgram reads it. Under the sigel-1.3 profile a line is read as SIGEL reads it: the first
// mnemonic anywhere in it, case-insensitive, then its operands as 32-bit integers; a line with no
// mnemonic is skipped; an operand beyond ±32767 becomes one with the same meaning under `def`.
// Throws ParseError naming the line; EmptyProgramError for a block or text without an instruction.
class EmptyProgramError : public ParseError {
 public:
  using ParseError::ParseError;
};
std::vector<Program> ParsePrograms(std::string_view text, const std::string& source, const ControllerDef& def);
std::vector<Program> LoadProgramsFile(const std::string& path, const ControllerDef& def);

// as LoadProgramsFile, for commands that take one program: a file of several is an error
Program LoadProgramFile(const std::string& path, const ControllerDef& def);

// --- print ------------------------------------------------------------------

// one line: "ADD 3,-7", "MOVE 5", "NOP"
std::string FormatInstruction(const Instruction& ins);

// one line per instruction, each ending in '\n'; ParseProgram(FormatProgram(p)) == p
std::string FormatProgram(const Program& program);

// as FormatProgram, with each line whose `effective` flag is false commented out as an intron
std::string FormatProgramMarked(const Program& program, const std::vector<bool>& effective);

}  // namespace sigel::vm
