// The compact binary form of a program, for storage: "SGP" + version byte 1, the line count as
// a little-endian uint32, then per line the opcode byte and its operands (Arity of them) as
// little-endian int16. A NOP takes 1 byte, MOVE 3, ADD 5.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sigel/vm/program.h"

namespace sigel::vm {

std::vector<std::uint8_t> EncodeProgram(const Program& program);

// throws InputError naming `source` and the byte offset of a bad header, opcode or length
Program DecodeProgramBytes(std::span<const std::uint8_t> bytes, const std::string& source = "<binary program>");

}  // namespace sigel::vm
