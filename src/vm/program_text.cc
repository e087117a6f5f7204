#include "sigel/vm/program_text.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"
#include "sigel/vm/decoded_program.h"

namespace sigel::vm {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool IsAlpha(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

// a cursor over one line that reports errors at 1-based columns
class LineReader {
 public:
  LineReader(std::string_view line, const std::string& source, int line_number)
      : line_(line), source_(source), line_number_(line_number) {}

  void SkipSpace() {
    while (pos_ < line_.size() && IsSpace(line_[pos_])) ++pos_;
  }
  bool AtEnd() {
    SkipSpace();
    return pos_ == line_.size();
  }
  bool Consume(char c) {
    SkipSpace();
    if (pos_ < line_.size() && line_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  std::string_view Word() {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < line_.size() && IsAlpha(line_[pos_])) ++pos_;
    return line_.substr(start, pos_ - start);
  }
  std::int16_t Operand(std::string_view what) {
    SkipSpace();
    const std::size_t start = pos_;
    std::size_t digits_from = pos_;
    if (digits_from < line_.size() && (line_[digits_from] == '+' || line_[digits_from] == '-')) ++digits_from;
    std::size_t end = digits_from;
    while (end < line_.size() && std::isdigit(static_cast<unsigned char>(line_[end])) != 0) ++end;
    if (end == digits_from) Fail(start, fmt::format("expected {} (an integer)", what));
    // from_chars does not take a leading '+'
    const std::size_t parse_from = line_[start] == '+' ? start + 1 : start;
    long long value = 0;
    const auto result = std::from_chars(line_.data() + parse_from, line_.data() + end, value);
    if (result.ec != std::errc{} || value < std::numeric_limits<std::int16_t>::min() ||
        value > std::numeric_limits<std::int16_t>::max()) {
      Fail(start, fmt::format("{} {} is out of range -32768..32767", what, line_.substr(start, end - start)));
    }
    pos_ = end;
    return static_cast<std::int16_t>(value);
  }
  std::size_t position() const { return pos_; }
  [[noreturn]] void Fail(std::size_t pos, const std::string& message) const {
    throw ParseError(source_, line_number_, static_cast<int>(pos) + 1, message);
  }

 private:
  std::string_view line_;
  const std::string& source_;
  int line_number_;
  std::size_t pos_ = 0;
};

Instruction ParseLine(LineReader& in) {
  const std::size_t op_pos = (in.SkipSpace(), in.position());
  const std::string_view word = in.Word();
  if (word.empty()) in.Fail(op_pos, "expected an instruction mnemonic");
  const auto op = ParseMnemonic(word);
  if (!op) in.Fail(op_pos, fmt::format("unknown instruction '{}'", word));
  Instruction ins;
  ins.op = *op;
  const int arity = Arity(*op);
  if (arity >= 1) ins.a = in.Operand(arity == 2 ? "first operand" : "operand");
  if (arity == 2) {
    if (!in.Consume(',')) in.Fail(in.position(), fmt::format("expected ',' and a second operand for {}", word));
    ins.b = in.Operand("second operand");
  }
  if (!in.AtEnd()) {
    in.Fail(in.position(), fmt::format("unexpected text after {} (it takes {} operand{})", Mnemonic(*op), arity,
                                       arity == 1 ? "" : "s"));
  }
  return ins;
}

// a line of sigel's strict text: an instruction, or blank
void AddLine(std::string_view line, const std::string& source, int line_number, Program& program) {
  LineReader reader(line, source, line_number);
  if (!reader.AtEnd()) {
    LineReader parser(line, source, line_number);
    program.code.push_back(ParseLine(parser));
  }
}

// calls line(text, number) for each line of `text`, its comment cut off
template <typename F>
void ForEachLine(std::string_view text, F line) {
  int line_number = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    std::string_view content = text.substr(begin, end - begin);
    if (const std::size_t hash = content.find('#'); hash != std::string_view::npos) content = content.substr(0, hash);
    line(content, line_number);
    if (end == text.size()) break;
    begin = end + 1;
  }
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// SIGEL's line reader (SIG_ProgramLine's readFromFile; docs/vm.md#the-sigel-13-profile): the line with its
// white space collapsed; each mnemonic is looked for anywhere in it, in SIGEL's order, and the
// last one found counts; the operands are the text after the line's first space, split at the
// comma. A line without a mnemonic is no instruction.
struct SigelLine {
  Instruction ins;
  std::int64_t a = 0, b = 0;  // the operands as written, 32-bit
};

constexpr std::array kSigelSearchOrder = {Opcode::kCopy,  Opcode::kLoad,  Opcode::kAdd, Opcode::kSub, Opcode::kMul,
                                          Opcode::kDiv,   Opcode::kMin,   Opcode::kMax, Opcode::kCmp, Opcode::kMove,
                                          Opcode::kSense, Opcode::kDelay, Opcode::kJmp, Opcode::kMod, Opcode::kNop};
static_assert(kSigelSearchOrder.size() == kAllOpcodes.size());

std::string Simplified(std::string_view line) {
  std::string out;
  for (char c : line) {
    if (IsSpace(c)) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::optional<SigelLine> ParseSigelLine(std::string_view line, const std::string& source, int line_number) {
  const std::string simple = Simplified(line);
  const std::string upper = Upper(simple);
  std::optional<Opcode> op;
  for (Opcode candidate : kSigelSearchOrder) {
    if (upper.find(Mnemonic(candidate)) != std::string::npos) op = candidate;
  }
  if (!op) return std::nullopt;
  SigelLine out;
  out.ins.op = *op;
  const int arity = Arity(*op);
  if (arity == 0) return out;
  const std::size_t space = simple.find(' ');
  const std::string rest = space == std::string::npos ? "" : simple.substr(space + 1);
  const std::size_t comma = rest.find(',');
  auto number = [&](std::string text, const char* what) -> std::int64_t {
    text = Simplified(text);
    std::int64_t v = 0;
    const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, text.data() + text.size(), v);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size() ||
        v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) {
      throw ParseError(source, line_number, 1,
                       fmt::format("{} {}: \"{}\" (after the line's first space) is not a 32-bit integer",
                                   Mnemonic(*op), what, text));
    }
    return v;
  };
  if (arity == 1) {
    out.a = number(rest.substr(0, comma), "operand");
  } else {
    if (comma == std::string::npos) {
      throw ParseError(source, line_number, 1, fmt::format("{}: expected two operands split by ','", Mnemonic(*op)));
    }
    out.a = number(rest.substr(0, comma), "first operand");
    out.b = number(rest.substr(comma + 1), "second operand");
  }
  return out;
}

bool FitsInt16(std::int64_t v) {
  return v >= std::numeric_limits<std::int16_t>::min() && v <= std::numeric_limits<std::int16_t>::max();
}

// operands beyond int16 become values with the same meaning to SIGEL under `def`: a register
// designator its register, a LOAD immediate its low 16 bits (the width is at most 16), a JMP
// offset one that lands where SIGEL's lands from every line of this program
Program ReduceSigelLines(const std::vector<SigelLine>& lines, const ControllerDef& def, const std::string& source,
                         const std::vector<int>& line_numbers) {
  Program program;
  const auto n = static_cast<std::int64_t>(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const SigelLine& l = lines[i];
    Instruction ins = l.ins;
    auto reduce = [&](std::int64_t v, bool second) -> std::int16_t {
      if (FitsInt16(v)) return static_cast<std::int16_t>(v);
      const Operands kind = Info(ins.op).operands;
      if (kind == Operands::kRegisterImmediate && second) {
        return static_cast<std::int16_t>(static_cast<std::uint16_t>(static_cast<std::uint32_t>(v) & 0xFFFFU));
      }
      if (kind == Operands::kOffset) {
        // (pc + 1 + k) rem n, negated when negative: k and k rem n agree while pc + 1 + k keeps its
        // sign for every pc, i.e. k >= 0, or k <= -n (then -n - ((-k) mod n) does too)
        const std::int64_t r = v >= 0 ? v % n : -n - ((-v) % n);
        if (FitsInt16(r)) return static_cast<std::int16_t>(r);
        throw ParseError(source, line_numbers[i], 1,
                         fmt::format("JMP offset {} in a program of {} lines has no equivalent within ±32767", v, n));
      }
      return static_cast<std::int16_t>(RegisterIndex(static_cast<int>(v), def.registers, Compat::kSigel13));
    };
    const int arity = Arity(ins.op);
    if (arity >= 1) ins.a = reduce(l.a, false);
    if (arity == 2) ins.b = reduce(l.b, true);
    program.code.push_back(ins);
  }
  return program;
}

bool IsBlockBegin(std::string_view line) { return Upper(line).find("PROGRAM BEGIN") != std::string::npos; }
bool IsBlockEnd(std::string_view line) { return Upper(line).find("PROGRAM END") != std::string::npos; }

}  // namespace

Program ParseProgram(std::string_view text, const std::string& source) {
  Program program;
  ForEachLine(text, [&](std::string_view line, int line_number) { AddLine(line, source, line_number, program); });
  return program;
}

Program LoadProgramFile(const std::string& path) { return ParseProgram(ReadTextFile(path, "program"), path); }

std::vector<Program> ParsePrograms(std::string_view text, const std::string& source, const ControllerDef& def) {
  const bool sigel = def.compat == Compat::kSigel13;
  bool has_blocks = false;
  ForEachLine(text,
              [&](std::string_view line, int) { has_blocks = has_blocks || IsBlockBegin(line) || IsBlockEnd(line); });

  std::vector<Program> programs;
  bool inside = !has_blocks;
  int block_line = 0;
  Program strict;
  std::vector<SigelLine> lenient;
  std::vector<int> lenient_lines;
  auto finish = [&](int line_number) {
    Program p = sigel ? ReduceSigelLines(lenient, def, source, lenient_lines) : std::move(strict);
    if (p.empty()) {
      throw EmptyProgramError(source, line_number, 1,
                              has_blocks ? "the program block holds no instruction" : "the file holds no instruction");
    }
    programs.push_back(std::move(p));
    strict = Program{};
    lenient.clear();
    lenient_lines.clear();
  };
  int last_line = 0;
  ForEachLine(text, [&](std::string_view line, int line_number) {
    last_line = line_number;
    if (has_blocks && IsBlockBegin(line) && IsBlockEnd(line)) {
      throw ParseError(source, line_number, 1, "PROGRAM BEGIN and PROGRAM END on one line: give each its own line");
    }
    if (has_blocks && IsBlockBegin(line)) {
      if (inside) {
        throw ParseError(source, line_number, 1, fmt::format("PROGRAM BEGIN inside the block of line {}", block_line));
      }
      // SIGEL writes the block's lines below its head: an instruction beside it would be lost
      const std::string upper = Upper(line);
      const std::size_t brace = upper.find('{', upper.find("PROGRAM BEGIN"));
      if (brace != std::string::npos &&
          line.substr(brace + 1).find_first_not_of(" \t\r\v\f") != std::string_view::npos) {
        throw ParseError(source, line_number, static_cast<int>(brace) + 2,
                         "text after PROGRAM BEGIN{: each instruction goes on a line of its own");
      }
      inside = true;
      block_line = line_number;
      return;
    }
    if (has_blocks && IsBlockEnd(line)) {
      if (!inside) throw ParseError(source, line_number, 1, "PROGRAM END without a PROGRAM BEGIN");
      finish(block_line);
      inside = false;
      return;
    }
    if (!inside) return;  // the rest of an .exp, .ind or pool file: names, fitness, history
    if (sigel) {
      if (auto l = ParseSigelLine(line, source, line_number)) {
        lenient.push_back(*l);
        lenient_lines.push_back(line_number);
      }
      return;
    }
    AddLine(line, source, line_number, strict);
  });
  if (has_blocks && inside) {
    throw ParseError(source, block_line, 1, "PROGRAM BEGIN without a PROGRAM END before the end of the file");
  }
  if (!has_blocks) finish(std::max(last_line, 1));
  return programs;
}

std::vector<Program> LoadProgramsFile(const std::string& path, const ControllerDef& def) {
  return ParsePrograms(ReadTextFile(path, "program"), path, def);
}

Program LoadProgramFile(const std::string& path, const ControllerDef& def) {
  std::vector<Program> programs = LoadProgramsFile(path, def);
  if (programs.size() != 1) {
    throw InputError(
        fmt::format("{}: holds {} programs (PROGRAM BEGIN blocks); this command takes one", path, programs.size()));
  }
  return std::move(programs.front());
}

std::string FormatInstruction(const Instruction& ins) {
  switch (Arity(ins.op)) {
    case 0:
      return std::string(Mnemonic(ins.op));
    case 1:
      return fmt::format("{} {}", Mnemonic(ins.op), ins.a);
    default:
      return fmt::format("{} {},{}", Mnemonic(ins.op), ins.a, ins.b);
  }
}

std::string FormatProgram(const Program& program) {
  std::string out;
  for (const Instruction& ins : program.code) {
    out += FormatInstruction(ins);
    out += '\n';
  }
  return out;
}

std::string FormatProgramMarked(const Program& program, const std::vector<bool>& effective) {
  std::string out;
  for (std::size_t i = 0; i < program.size(); ++i) {
    if (i < effective.size() && !effective[i]) out += "# intron: ";
    out += FormatInstruction(program.code[i]);
    out += '\n';
  }
  return out;
}

}  // namespace sigel::vm
