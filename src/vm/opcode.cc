#include "sigel/vm/opcode.h"

#include <cctype>
#include <optional>
#include <string>
#include <string_view>

namespace sigel::vm {

namespace {

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) != static_cast<unsigned char>(b[i])) return false;
  }
  return true;
}

}  // namespace

std::string MnemonicList() {
  std::string out;
  for (Opcode op : kAllOpcodes) {
    if (!out.empty()) out += ' ';
    out += Mnemonic(op);
  }
  return out;
}

std::optional<Opcode> ParseMnemonic(std::string_view text) {
  for (Opcode op : kAllOpcodes) {
    if (EqualsIgnoreCase(text, Mnemonic(op))) return op;
  }
  return std::nullopt;
}

}  // namespace sigel::vm
