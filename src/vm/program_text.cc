#include "sigel/vm/program_text.h"

#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sigel/common/error.h"
#include "sigel/common/text_file.h"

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

}  // namespace

Program ParseProgram(std::string_view text, const std::string& source) {
  Program program;
  int line_number = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    std::string_view line = text.substr(begin, end - begin);
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    LineReader reader(line, source, line_number);
    if (!reader.AtEnd()) {
      LineReader parser(line, source, line_number);
      program.code.push_back(ParseLine(parser));
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  return program;
}

Program LoadProgramFile(const std::string& path) { return ParseProgram(ReadTextFile(path, "program"), path); }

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
