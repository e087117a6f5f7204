#include "sigel/vm/program_binary.h"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sigel/common/error.h"

namespace sigel::vm {

namespace {

constexpr std::array<std::uint8_t, 4> kMagic = {'S', 'G', 'P', 1};

void PutInt16(std::vector<std::uint8_t>& out, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  out.push_back(static_cast<std::uint8_t>(u & 0xff));
  out.push_back(static_cast<std::uint8_t>(u >> 8));
}

[[noreturn]] void Fail(const std::string& source, std::size_t offset, const std::string& what) {
  throw InputError(fmt::format("{}: byte {}: {}", source, offset, what));
}

}  // namespace

std::vector<std::uint8_t> EncodeProgram(const Program& program) {
  std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
  out.reserve(8 + program.size() * 5);
  const auto n = static_cast<std::uint32_t>(program.size());
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<std::uint8_t>((n >> shift) & 0xff));
  for (const Instruction& ins : program.code) {
    out.push_back(static_cast<std::uint8_t>(Index(ins.op)));
    if (Arity(ins.op) >= 1) PutInt16(out, ins.a);
    if (Arity(ins.op) == 2) PutInt16(out, ins.b);
  }
  return out;
}

Program DecodeProgramBytes(std::span<const std::uint8_t> bytes, const std::string& source) {
  if (bytes.size() < 8) Fail(source, 0, fmt::format("too short for a program header ({} bytes)", bytes.size()));
  for (std::size_t i = 0; i < 3; ++i) {
    if (bytes[i] != kMagic[i]) Fail(source, i, "not a sigel binary program (bad magic)");
  }
  if (bytes[3] != kMagic[3]) Fail(source, 3, fmt::format("unsupported binary program version {}", bytes[3]));
  std::uint32_t n = 0;
  for (int i = 0; i < 4; ++i) n |= static_cast<std::uint32_t>(bytes[4 + static_cast<std::size_t>(i)]) << (8 * i);
  // every line takes at least one byte: reject absurd counts before allocating
  if (n > bytes.size() - 8)
    Fail(source, 4, fmt::format("line count {} exceeds the {} bytes that follow", n, bytes.size() - 8));

  Program program;
  program.code.reserve(n);
  std::size_t pos = 8;
  auto get16 = [&](const char* what) {
    if (pos + 2 > bytes.size()) Fail(source, pos, fmt::format("truncated {} of line {}", what, program.size() + 1));
    const auto u = static_cast<std::uint16_t>(bytes[pos] | (bytes[pos + 1] << 8));
    pos += 2;
    return static_cast<std::int16_t>(u);
  };
  for (std::uint32_t line = 0; line < n; ++line) {
    if (pos >= bytes.size()) Fail(source, pos, fmt::format("truncated: line {} of {} is missing", line + 1, n));
    if (bytes[pos] >= kOpcodeCount)
      Fail(source, pos, fmt::format("unknown opcode {} on line {}", bytes[pos], line + 1));
    Instruction ins;
    ins.op = static_cast<Opcode>(bytes[pos++]);
    if (Arity(ins.op) >= 1) ins.a = get16("operand");
    if (Arity(ins.op) == 2) ins.b = get16("second operand");
    program.code.push_back(ins);
  }
  if (pos != bytes.size()) Fail(source, pos, fmt::format("{} trailing bytes after the last line", bytes.size() - pos));
  return program;
}

}  // namespace sigel::vm
