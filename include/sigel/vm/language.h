// The "language" of an experiment: which instructions may appear in a program and how often
// random generation draws each (relative integer weights; 0 = not allowed).
#pragma once

#include <array>
#include <cstdint>

#include "sigel/vm/opcode.h"

namespace sigel::vm {

class Language {
 public:
  // --- construction ---------------------------------------------------------
  // every instruction allowed, each with weight 1000 (SIGEL's default for a new experiment)
  static Language AllInstructions();
  // SIGEL's shipped walking experiments: 850 for eleven ops, MOVE 1000, SENSE 50, no JMP/NOP
  static Language SigelWalking();
  // nothing allowed; add instructions with SetWeight
  static Language Empty();

  void SetWeight(Opcode op, std::uint32_t weight);

  // --- queries --------------------------------------------------------------
  std::uint32_t Weight(Opcode op) const { return weights_[static_cast<std::size_t>(Index(op))]; }
  bool Allows(Opcode op) const { return Weight(op) > 0; }
  std::uint64_t TotalWeight() const;

  bool operator==(const Language&) const = default;

 private:
  Language() = default;
  std::array<std::uint32_t, kOpcodeCount> weights_{};
};

}  // namespace sigel::vm
