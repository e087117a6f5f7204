#include "sigel/vm/program_binary.h"

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sigel/common/error.h"
#include "sigel/common/rng.h"
#include "sigel/vm/program_generator.h"
#include "sigel/vm/program_text.h"

namespace sigel::vm {
namespace {

std::string ErrorOf(const std::vector<std::uint8_t>& bytes) {
  try {
    DecodeProgramBytes(bytes, "pop.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProgramBinary, RoundTripOfRandomPrograms) {
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const Program p = RandomProgram(Language::AllInstructions(), 0, 300, rng);
    EXPECT_EQ(DecodeProgramBytes(EncodeProgram(p)), p);
  }
}

TEST(ProgramBinary, IsCompact) {
  const Program p = ParseProgram("NOP\nMOVE -3\nADD 1,-2\n");
  const std::vector<std::uint8_t> bytes = EncodeProgram(p);
  EXPECT_EQ(bytes.size(), 8u + 1 + 3 + 5);
  EXPECT_EQ(bytes, (std::vector<std::uint8_t>{'S', 'G', 'P', 1, 3, 0, 0, 0, 10, 12, 0xfd, 0xff, 0, 1, 0, 0xfe, 0xff}));
}

TEST(ProgramBinary, CorruptInputGivesClearErrors) {
  const std::vector<std::uint8_t> good = EncodeProgram(ParseProgram("ADD 1,2\nMOVE 3\n"));
  EXPECT_NE(ErrorOf({1, 2, 3}).find("too short"), std::string::npos);
  std::vector<std::uint8_t> bad = good;
  bad[0] = 'X';
  EXPECT_NE(ErrorOf(bad).find("bad magic"), std::string::npos);
  bad = good;
  bad[3] = 9;
  EXPECT_NE(ErrorOf(bad).find("version 9"), std::string::npos);
  bad = good;
  bad[8] = 200;
  EXPECT_NE(ErrorOf(bad).find("unknown opcode 200 on line 1"), std::string::npos);
  bad = good;
  bad.pop_back();
  EXPECT_NE(ErrorOf(bad).find("truncated"), std::string::npos);
  bad = good;
  bad.push_back(0);
  EXPECT_NE(ErrorOf(bad).find("trailing"), std::string::npos);
  bad = good;
  bad[7] = 0x7f;  // a line count of about 2 billion
  EXPECT_NE(ErrorOf(bad).find("exceeds"), std::string::npos);
  EXPECT_EQ(ErrorOf(bad).rfind("pop.bin: byte ", 0), 0u);
}

TEST(ProgramBinary, RandomBytesNeverCrash) {
  Rng rng(9);
  const std::vector<std::uint8_t> good = EncodeProgram(RandomProgram(Language::AllInstructions(), 20, 20, rng));
  int accepted = 0;
  for (int i = 0; i < 5000; ++i) {
    std::vector<std::uint8_t> bytes = good;
    // flip a few bytes, or cut the tail
    for (int k = 0; k < 3; ++k) bytes[rng.Below(bytes.size())] = static_cast<std::uint8_t>(rng.Below(256));
    if (rng.Below(2) == 0) bytes.resize(rng.Below(bytes.size() + 1));
    try {
      const Program p = DecodeProgramBytes(bytes);
      EXPECT_EQ(EncodeProgram(p), bytes);  // whatever decodes re-encodes to the same bytes
      ++accepted;
    } catch (const InputError&) {
    }
  }
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace sigel::vm
