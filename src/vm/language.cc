#include "sigel/vm/language.h"

#include <cstdint>

namespace sigel::vm {

Language Language::AllInstructions() {
  Language language;
  language.weights_.fill(1000);
  return language;
}

Language Language::SigelWalking() {
  Language language;
  language.weights_.fill(850);
  language.SetWeight(Opcode::kMove, 1000);
  language.SetWeight(Opcode::kSense, 50);
  language.SetWeight(Opcode::kJmp, 0);
  language.SetWeight(Opcode::kNop, 0);
  return language;
}

Language Language::Empty() { return Language{}; }

void Language::SetWeight(Opcode op, std::uint32_t weight) { weights_[static_cast<std::size_t>(Index(op))] = weight; }

std::uint64_t Language::TotalWeight() const {
  std::uint64_t total = 0;
  for (std::uint32_t w : weights_) total += w;
  return total;
}

}  // namespace sigel::vm
