#include "sigel/export/c_controller.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <string_view>

#include "sigel/common/error.h"
#include "sigel/common/version.h"
#include "sigel/sim/robot.h"
#include "sigel/vm/decoded_program.h"
#include "sigel/vm/effective_code.h"
#include "sigel/vm/opcode.h"
#include "sigel/vm/program_text.h"

namespace sigel::exporter {

namespace {

// every occurrence of `from` in `text` replaced by `to`
std::string ReplaceAll(std::string text, std::string_view from, std::string_view to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// the headers of standard C (C99, C11, C17 and C23)
constexpr std::array<std::string_view, 31> kStandardHeaders = {
    "assert",    "complex", "ctype",  "errno", "fenv",   "float",       "inttypes", "iso646",
    "limits",    "locale",  "math",   "setjmp", "signal", "stdalign",   "stdarg",   "stdatomic",
    "stdbit",    "stdbool", "stdckdint", "stddef", "stdint", "stdio",   "stdlib",   "stdnoreturn",
    "string",    "tgmath",  "threads", "time",  "uchar",  "wchar",       "wctype"};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// text that may stand inside a C comment
std::string CommentSafe(std::string s) { return ReplaceAll(ReplaceAll(std::move(s), "*/", "* /"), "/*", "/ *"); }

std::string Ticks64(vm::Ticks t) { return fmt::format("INT64_C({})", t); }

// one decoded instruction as the body of its case: the opcode table's C statement with its
// operands filled in, then the time it takes and where control goes
std::string CaseBody(const vm::DecodedInstruction& ins, std::uint32_t next) {
  std::string body(vm::Info(ins.op).c);
  body = ReplaceAll(body, "$jump",
                    fmt::format("{{ t += {}; pc = {}u; break; }}", Ticks64(ins.taken_duration), ins.target));
  body = ReplaceAll(body, "$a", fmt::format("r[{}]", ins.a));
  body = ReplaceAll(body, "$b", fmt::format("r[{}]", ins.b));
  body = ReplaceAll(body, "$v", fmt::format("{}", ins.value));
  body = ReplaceAll(body, "$f", "s->flag");
  body = ReplaceAll(body, "$t", "t");
  if (!body.empty()) body += "\n      ";
  return body + fmt::format("t += {}; pc = {}u; break;", Ticks64(ins.duration), next);
}

}  // namespace

CExportDef DescribeRobot(const sim::Robot& robot, const vm::ControllerDef& controller) {
  CExportDef def;
  def.controller = controller;
  def.timestep = robot.timestep();
  for (const sim::SensorChannel& c : robot.channels()) def.sensors.push_back({c.name, sim::DescribeReading(c)});
  for (const sim::ActuatorInfo& a : robot.actuators()) {
    def.actuators.push_back({a.name, a.kind == sim::ActuatorKind::kForce, a.lo, a.hi, a.rest});
  }
  return def;
}

void CheckCName(const std::string& name) {
  bool ok = !name.empty() && std::isdigit(static_cast<unsigned char>(name[0])) == 0;
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_');
  if (!ok) {
    throw InputError(fmt::format("C name \"{}\": use letters, digits and '_', not starting with a digit", name));
  }
  // NAME.h found before the system's would break every file that includes that header, the
  // controller's own <stdint.h> first; lower case: some file systems ignore case
  const std::string header = Lower(name);
  if (std::find(kStandardHeaders.begin(), kStandardHeaders.end(), header) != kStandardHeaders.end()) {
    throw InputError(fmt::format(
        "C name \"{}\": its header {}.h would shadow the standard C header <{}.h> for every file compiled beside it; "
        "choose another file name",
        name, name, header));
  }
}

CController ExportC(const vm::Program& program, const CExportDef& def) {
  CheckCName(def.name);
  const vm::ControllerDef& c = def.controller;
  if (c.compat != vm::Compat::kNone) {
    throw InputError(fmt::format(
        "controller.compat = \"{}\": the C export writes sigel's own semantics only; export the program from an "
        "experiment with compat = \"none\" (docs/vm.md lists where the two differ)",
        vm::CompatName(c.compat)));
  }
  const vm::DecodedProgram decoded = vm::DecodeEffective(program, c);
  const vm::Ticks step = vm::SecondsToTicks(def.timestep);
  if (step <= 0) throw InputError(fmt::format("timestep {} s: the control period must be positive", def.timestep));
  const std::string& n = def.name;
  const std::string N = Upper(n);
  const int bits = c.register_bits;
  const auto sensors = def.sensors.size();
  const auto actuators = def.actuators.size();
  const std::size_t max_commands = actuators > 0 ? decoded.MaxCommandsPerRun(step) : 0;

  // --- the header ---------------------------------------------------------------------------
  std::string h;
  h += fmt::format("/* {}.h: an evolved controller, exported by {}.\n", n, VersionLine());
  for (const std::string& line : def.provenance) h += fmt::format(" * {}\n", CommentSafe(line));
  h += fmt::format(
      " * {} program lines, {} effective (introns stripped, their time folded in).\n *\n"
      " * Call {}_init once, then {}_step once per control period ({} s = {}_STEP_TICKS ticks of\n"
      " * 1 ns). sensors[i] is channel i's reading s in [0, 1] (below) as the register value\n"
      " * floor(clamp(s, 0, 1) * {}) - {}. Each command is a MOVE issued in that period: actuator,\n"
      " * raw register value and start time in ticks since init. The actuator's control is\n"
      " *   v = clamp(value / {}_COMMAND_FULL, -1, 1), control = lo + (v + 1) / 2 * (hi - lo);\n"
      " * a force actuator keeps it for {}_MOVE_TICKS and then returns to its rest control, a\n"
      " * position actuator holds its target until the next command.\n */\n",
      program.size(), decoded.code.size(), n, n, def.timestep, N, (1 << bits) - 1, 1 << (bits - 1), N, N);
  h += fmt::format("#ifndef {0}_H\n#define {0}_H\n\n#include <stdint.h>\n\n", N);
  h += fmt::format("#define {}_REGISTERS {}\n", N, c.registers);
  h += fmt::format("#define {}_REGISTER_BITS {}\n", N, bits);
  h += fmt::format("#define {}_SENSORS {}\n", N, sensors);
  h += fmt::format("#define {}_ACTUATORS {}\n", N, actuators);
  h += fmt::format("#define {}_TICKS_PER_SECOND INT64_C({})\n", N, vm::kTicksPerSecond);
  h += fmt::format("#define {}_STEP_TICKS {}\n", N, Ticks64(step));
  h += fmt::format("#define {}_MOVE_TICKS {}\n", N, Ticks64(decoded.move_duration));
  h += fmt::format("#define {}_COMMAND_FULL {}\n", N, bits > 1 ? (1 << (bits - 1)) - 1 : 1);
  h +=
      fmt::format("/* the most commands one {}_step can return */\n#define {}_MAX_COMMANDS {}\n\n", n, N, max_commands);
  h += "/* sensor channels */\n";
  for (std::size_t i = 0; i < sensors; ++i) {
    h +=
        fmt::format("/*   {:2}: {}: {} */\n", i, CommentSafe(def.sensors[i].name), CommentSafe(def.sensors[i].reading));
  }
  h += "/* actuators: control range lo..hi, rest control */\n";
  for (std::size_t i = 0; i < actuators; ++i) {
    const CActuator& a = def.actuators[i];
    h += fmt::format("/*   {:2}: {} ({}): {:.9g} .. {:.9g}, rest {:.9g} */\n", i, CommentSafe(a.name),
                     a.force ? "force" : "position", a.lo, a.hi, a.rest);
  }
  h += fmt::format(
      "\ntypedef struct {{\n  int32_t r[{0}_REGISTERS];\n  int32_t flag;\n  uint32_t pc;\n  int64_t now;\n"
      "  int64_t next_start;\n}} {1}_state;\n\n"
      "typedef struct {{\n  int32_t actuator;\n  int32_t value;\n  int64_t time;\n}} {1}_command;\n\n",
      N, n);
  if (actuators > 0) {
    h += fmt::format(
        "extern const double {0}_control_lo[{1}_ACTUATORS];\nextern const double {0}_control_hi[{1}_ACTUATORS];\n"
        "extern const double {0}_control_rest[{1}_ACTUATORS];\n\n",
        n, N);
  }
  h += fmt::format("void {0}_init({0}_state *s);\n", n);
  h += fmt::format(
      "/* returns how many commands it wrote; commands must hold {1}_MAX_COMMANDS */\n"
      "int {0}_step({0}_state *s, const int32_t sensors[], {0}_command commands[]);\n\n#endif\n",
      n, N);

  // --- the source -----------------------------------------------------------------------------
  std::string src;
  src += fmt::format("/* {}.c: see {}.h. Generated by {}. */\n#include \"{}.h\"\n\n", n, n, VersionLine(), n);
  if (actuators > 0) {
    const auto row = [&](auto field) {
      std::string s;
      for (std::size_t i = 0; i < actuators; ++i)
        s += fmt::format("{}{:.17g}", i > 0 ? ", " : "", field(def.actuators[i]));
      return s;
    };
    src += fmt::format("const double {}_control_lo[{}_ACTUATORS] = {{{}}};\n", n, N,
                       row([](const CActuator& a) { return a.lo; }));
    src += fmt::format("const double {}_control_hi[{}_ACTUATORS] = {{{}}};\n", n, N,
                       row([](const CActuator& a) { return a.hi; }));
    src += fmt::format("const double {}_control_rest[{}_ACTUATORS] = {{{}}};\n\n", n, N,
                       row([](const CActuator& a) { return a.rest; }));
  }
  src += fmt::format(
      "/* two's complement at {0} bits, without implementation-defined conversions */\n"
      "static int32_t W(int32_t x) {{\n"
      "  const uint32_t u = (uint32_t)x & UINT32_C({1});\n"
      "  return (u & UINT32_C({2})) != 0 ? (int32_t)(u - UINT32_C({2})) - INT32_C({2}) : (int32_t)u;\n}}\n\n",
      bits, (std::uint32_t{1} << bits) - 1, std::uint32_t{1} << (bits - 1));
  src +=
      "/* the residue of a modulo |b| in [0, |b|); 0 for b = 0 */\n"
      "static int32_t MODULO(int32_t a, int32_t b) {\n"
      "  int32_t m, r;\n  if (b == 0) return 0;\n  m = b < 0 ? -b : b;\n  r = a % m;\n  return W(r < 0 ? r + m : "
      "r);\n}\n\n"
      "static int32_t MAXIMUM(int32_t a, int32_t b) { return a > b ? a : b; }\n"
      "static int32_t MINIMUM(int32_t a, int32_t b) { return a < b ? a : b; }\n"
      "static int32_t NOT_ABOVE(int32_t a, int32_t b) { return a <= b; }\n\n"
      "/* value mod size for a positive size, the mathematical residue */\n"
      "static uint32_t INDEX(int32_t value, int32_t size) {\n"
      "  const int32_t r = value % size;\n  return (uint32_t)(r < 0 ? r + size : r);\n}\n\n";
  src += fmt::format(
      "/* DELAY's wait: |a| ms, at most {} ticks */\n"
      "static int64_t DELAY(int32_t a) {{\n"
      "  const int64_t wait = (int64_t)(a < 0 ? -a : a) * INT64_C({});\n"
      "  return wait < {} ? wait : {};\n}}\n\n",
      decoded.max_delay, vm::kTicksPerMillisecond, Ticks64(decoded.max_delay), Ticks64(decoded.max_delay));
  src += sensors > 0 ? fmt::format("#define SENSE(x) (r[0] = sensors[INDEX((x), {}_SENSORS)])\n", N)
                     : std::string("#define SENSE(x) ((void)(x)) /* no sensors: R0 stays */\n");
  src += actuators > 0 ? fmt::format(
                             "#define MOVE(x) \\\n  (commands[n].actuator = (int32_t)INDEX((x), {}_ACTUATORS), "
                             "commands[n].value = r[0], commands[n].time = t, ++n)\n\n",
                             N)
                       : std::string("#define MOVE(x) ((void)(x)) /* no actuators */\n\n");
  // the decoder only uses INDEX, MODULO, W and DELAY where the program needs them: keep the
  // unused ones from -Wunused-function
  src +=
      "static void keep_helpers(void) { (void)W; (void)MODULO; (void)MAXIMUM; (void)MINIMUM; (void)NOT_ABOVE; "
      "(void)INDEX; (void)DELAY; }\n\n";
  src += fmt::format(
      "void {0}_init({0}_state *s) {{\n  int i;\n  for (i = 0; i < {1}_REGISTERS; ++i) s->r[i] = 0;\n"
      "  s->flag = 0;\n  s->pc = {2}u;\n  s->now = 0;\n  s->next_start = {3};\n  keep_helpers();\n}}\n\n",
      n, N, decoded.entry, Ticks64(decoded.entry_delay));
  src += fmt::format(
      "int {0}_step({0}_state *s, const int32_t sensors[], {0}_command commands[]) {{\n"
      "  int32_t *r = s->r;\n  const int64_t end = s->now + {1}_STEP_TICKS;\n  int64_t t = s->next_start;\n"
      "  uint32_t pc = s->pc;\n  int n = 0;\n  (void)sensors;\n  (void)commands;\n  (void)r;\n  s->now = end;\n",
      n, N);
  if (!decoded.code.empty()) {
    src += "  while (t < end) {\n    switch (pc) {\n";
    const auto count = static_cast<std::uint32_t>(decoded.code.size());
    for (std::uint32_t i = 0; i < count; ++i) {
      const vm::DecodedInstruction& ins = decoded.code[i];
      const std::uint32_t line = decoded.source_line[i];
      src += fmt::format("    case {}u: /* line {}: {} */\n      {}\n", i, line + 1,
                         CommentSafe(vm::FormatInstruction(program.code[line])),
                         CaseBody(ins, i + 1 == count ? 0 : i + 1));
    }
    src += "    default:\n      pc = 0u; /* unreachable: pc is always a case */\n      break;\n    }\n  }\n";
  }
  src += "  s->pc = pc;\n  s->next_start = t;\n  return n;\n}\n";
  return {n + ".h", h, src};
}

}  // namespace sigel::exporter
