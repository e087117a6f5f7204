#include "sigel/vm/controller_def.h"

#include <string>

#include <gtest/gtest.h>

#include "sigel/common/error.h"

namespace sigel::vm {
namespace {

std::string ErrorOf(const ControllerDef& def) {
  try {
    Validate(def);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerDef, DefaultsAreSigels) {
  const ControllerDef def;
  EXPECT_EQ(def.registers, 8);
  EXPECT_EQ(def.register_bits, 8);
  EXPECT_EQ(def.max_delay_ms, 5000);
  EXPECT_EQ(InstructionTicks(def, Opcode::kAdd), 1'000'000);
  EXPECT_EQ(InstructionTicks(def, Opcode::kMove), 100'000'000);
  EXPECT_EQ(ErrorOf(def), "");
}

// the field an error names; the experiment file adds "controller." and the line
std::string KeyOf(const ControllerDef& def) {
  try {
    Validate(def);
  } catch (const InputError& e) {
    return e.key();
  }
  return "";
}

TEST(ControllerDef, BadValuesNameTheirKey) {
  ControllerDef def;
  def.register_bits = 17;
  EXPECT_EQ(ErrorOf(def), "register_bits: = 17: must be in 1..16");
  def.register_bits = 17;
  EXPECT_EQ(KeyOf(def), "register_bits");
  def = {};
  def.register_bits = 0;
  EXPECT_EQ(KeyOf(def), "register_bits");
  def = {};
  def.registers = 0;
  EXPECT_EQ(KeyOf(def), "registers");
  def = {};
  def.registers = 33;
  EXPECT_EQ(KeyOf(def), "registers");
  def = {};
  def.max_delay_ms = -1;
  EXPECT_EQ(KeyOf(def), "max_delay_ms");
  def = {};
  def.instruction_time = 0.0;
  EXPECT_EQ(KeyOf(def), "instruction_time");
  def = {};
  def.move_time = -0.1;
  EXPECT_EQ(KeyOf(def), "move_time");
  def = {};
  def.move_time = 1e-12;
  EXPECT_NE(ErrorOf(def).find("resolution"), std::string::npos);
  def = {};
  def.language = Language::Empty();
  EXPECT_EQ(KeyOf(def), "instructions");
}

TEST(ControllerDef, TicksRoundToNanoseconds) {
  EXPECT_EQ(SecondsToTicks(0.002), 2'000'000);
  EXPECT_EQ(SecondsToTicks(0.1), 100'000'000);
  EXPECT_DOUBLE_EQ(TicksToSeconds(1'500'000'000), 1.5);
}

}  // namespace
}  // namespace sigel::vm
