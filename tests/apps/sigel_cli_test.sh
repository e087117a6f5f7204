#!/usr/bin/env bash
# End-to-end checks of the sigel command line: outputs, exit codes (0 ok, 1 bad input, 2 usage)
# and error messages. Usage: sigel_cli_test.sh PATH/TO/sigel SOURCE_DIR
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# the sample program issues its commands at the times its instructions dictate
"$sigel" vm run "$src/experiments/programs/oscillator.txt" --duration 1 >"$tmp/run.txt"
check "vm run exits 0" test $? -eq 0
check "vm run first command" grep -q "^t=0.0030 s  MOVE actuator 0  value +0.7874$" "$tmp/run.txt"
check "vm run summary" grep -q "^8 actuator commands, 27 instructions executed" "$tmp/run.txt"

# stripping introns changes no command and no time
"$sigel" vm run "$src/experiments/programs/oscillator.txt" --duration 5 | grep '^t=' >"$tmp/full.txt"
"$sigel" vm run "$src/experiments/programs/oscillator.txt" --duration 5 --strip | grep '^t=' >"$tmp/stripped.txt"
check "strip keeps commands" cmp -s "$tmp/full.txt" "$tmp/stripped.txt"
check "strip run is not empty" test -s "$tmp/full.txt"

# generate -> analyse -> binary
"$sigel" vm generate --seed 4 --min-length 50 --max-length 50 >"$tmp/gen.txt"
check "generate makes 50 lines" test "$(wc -l <"$tmp/gen.txt")" -eq 50
"$sigel" vm generate --seed 4 --min-length 50 --max-length 50 >"$tmp/gen2.txt"
check "generate is reproducible" cmp -s "$tmp/gen.txt" "$tmp/gen2.txt"
"$sigel" vm analyse "$tmp/gen.txt" | tail -n 1 >"$tmp/analyse.txt"
check "analyse counts effective lines" grep -Eq "^# effective: [0-9]+ of 50 lines$" "$tmp/analyse.txt"
"$sigel" vm generate --seed 4 --min-length 50 --max-length 50 --binary "$tmp/gen.bin"
check "binary is written" test -s "$tmp/gen.bin"

# bench prints its headline figure as the last line
"$sigel" bench vm --seconds 0.2 | tail -n 1 >"$tmp/bench.txt"
check "bench vm last line" grep -Eq "^instructions_per_second: [0-9]+$" "$tmp/bench.txt"

# bad input: exit 1 with file, line and column
printf 'ADD 1,2\nMOVE 1,2\n' >"$tmp/bad.txt"
"$sigel" vm run "$tmp/bad.txt" 2>"$tmp/err.txt"
check "bad program exits 1" test $? -eq 1
check "bad program names file:line:column" grep -q "bad.txt:2:7: unexpected text after MOVE" "$tmp/err.txt"
"$sigel" vm run "$tmp/missing.txt" 2>"$tmp/err.txt"
check "missing program exits 1" test $? -eq 1
check "missing program named" grep -q "missing.txt: program file not found" "$tmp/err.txt"
"$sigel" vm run "$src/experiments/programs/oscillator.txt" --register-bits 17 2>"$tmp/err.txt"
check "bad controller exits 1" test $? -eq 1
check "bad controller names key" grep -q "command line: controller.register_bits: = 17: must be in 1..16" "$tmp/err.txt"

# robots and evaluation
"$sigel" robots >"$tmp/robots.txt"
for r in hopper caterpillar biped tripod quadruped hexapod; do
  check "robots lists $r" grep -q "^$r$" "$tmp/robots.txt"
done
check "robots shows the settled start" grep -q "start: qpos0, settled in [0-9.]* s at torso height 0.18" "$tmp/robots.txt"
"$sigel" eval quadruped "$src/experiments/programs/oscillator.txt" --duration 10 --json >"$tmp/eval.json"
check "eval exits 0" test $? -eq 0
distance=$(sed -E 's/.*"distance":([0-9.e+-]+).*/\1/' "$tmp/eval.json")
check "oscillator walks the quadruped over 0.1 m in 10 s" awk -v d="$distance" 'BEGIN { exit !(d > 0.1) }'
for key in fitness distance end_reason steps wall_seconds; do
  check "eval json has $key" grep -q "\"$key\":" "$tmp/eval.json"
done
"$sigel" eval hexapod "$src/experiments/programs/oscillator.txt" --duration 1 --trajectory "$tmp/traj.json" >/dev/null
check "trajectory written" grep -q '"frames":' "$tmp/traj.json"
"$sigel" eval "$src/tests/data/broken/unknown_attribute.xml" "$src/experiments/programs/oscillator.txt" 2>"$tmp/err.txt"
check "broken model exits 1" test $? -eq 1
check "broken model quotes MuJoCo" grep -q "unknown_attribute.xml: MuJoCo cannot load the model: .*colour" "$tmp/err.txt"
"$sigel" eval quadruped "$src/experiments/programs/oscillator.txt" --fitness fastest 2>"$tmp/err.txt"
check "unknown fitness exits 1" test $? -eq 1
printf '[robot]\nmodel = "tripod"\n[evolution]\npopulation = 20\n' >"$tmp/exp.toml"
"$sigel" check "$tmp/exp.toml" >"$tmp/check.txt"
check "check accepts a valid experiment" grep -q "ok: .*robot tripod" "$tmp/check.txt"
check "check reports the settle" grep -q "^  start: qpos0, settled in [0-9.]* s at torso height 0.18" "$tmp/check.txt"
printf '[robot]\nmodel = "%s"\nsettle_time = 0.5\n' "$src/tests/data/swinging.xml" >"$tmp/swing.toml"
"$sigel" check "$tmp/swing.toml" >"$tmp/check.txt" 2>"$tmp/err.txt"
check "a robot that does not come to rest passes check" test $? -eq 0
check "... with a warning" grep -q "^sigel: warning: robot swinging: qpos0, did not come to rest in 0.5 s" "$tmp/err.txt"
printf '[robot]\nmodel = "tripod"\nlegs = 3\n' >"$tmp/bad.toml"
"$sigel" check "$tmp/bad.toml" 2>"$tmp/err.txt"
check "check rejects an unknown key" grep -q "bad.toml:3: robot.legs: unknown key" "$tmp/err.txt"
"$sigel" bench eval --seconds 0.5 --duration 1 | tail -n 1 >"$tmp/bench_eval.txt"
check "bench eval last line" grep -Eq "^ratio: [0-9.]+$" "$tmp/bench_eval.txt"

# a small evolution: same digest on 1 and 2 threads, status, export, refusal to overwrite
cat >"$tmp/tiny.toml" <<'TOML'
name = "tiny"
seed = 7
runs = 2
[robot]
model = "hopper"
[simulation]
duration = 0.3
[evolution]
population = 8
generations = 2
min_length = 5
max_length = 30
TOML
"$sigel" run "$tmp/tiny.toml" --out "$tmp/t1" --threads 1 >"$tmp/run1.txt"
check "run exits 0" test $? -eq 0
check "run prints the best per run" grep -q "^run 1: best nice_walking" "$tmp/run1.txt"
check "run says how to look at the result" grep -q "^  [^ ]*sigel export .* --best > best.txt" "$tmp/run1.txt"
# the commands it prints work as printed, from here: the binary's real path, not a bare `sigel`
status_line=$(grep "^  [^ ]*sigel status " "$tmp/run1.txt" | sed 's/^  //')
check "run prints the binary's real path" test "$(realpath "$(echo "$status_line" | cut -d' ' -f1)")" = "$(realpath "$sigel")"
$status_line >/dev/null
check "the printed status command works" test $? -eq 0
check "run says how to render the best" grep -q "^  [^ ]*sigel render $tmp/t1 --best --out $tmp/t1/best.mp4$" "$tmp/run1.txt"
"$sigel" run "$tmp/tiny.toml" --out "$tmp/t2" --threads 2 --quiet >/dev/null
"$sigel" status "$tmp/t1" --json >"$tmp/s1.json"
"$sigel" status "$tmp/t2" --json >"$tmp/s2.json"
check "status json lists both runs" grep -q '"run":1' "$tmp/s1.json"
check "1 and 2 threads give the same digests" cmp -s "$tmp/s1.json" "$tmp/s2.json"
check "the two runs differ" test "$(grep -o '"digest":"[0-9a-f]*"' "$tmp/s1.json" | sort -u | wc -l)" -eq 2
"$sigel" status "$tmp/t1" >"$tmp/status.txt"
check "status text" grep -q "^run 0: generation 2/2 (finished), best fitness" "$tmp/status.txt"
"$sigel" export "$tmp/t1" --best >"$tmp/best.txt"
check "export names the best" grep -q "^# sigel best program of" "$tmp/best.txt"
"$sigel" vm analyse "$tmp/best.txt" >/dev/null
check "the exported program parses" test $? -eq 0
# an output path onto the folder's own database is refused, and the database is intact
"$sigel" report "$tmp/t1" --out "$tmp/t1/sigel.db" 2>"$tmp/err.txt"
check "report --out onto the database is refused" grep -q "sigel.db: is a database or a store's file" "$tmp/err.txt"
check "... and the database still opens" "$sigel" status "$tmp/t1" --json
# the best as a C controller: it compiles as strict C99, from an output folder and from a file
"$sigel" export "$tmp/t1" --best --format c --out "$tmp/c/hop.c" >"$tmp/cexport.txt" 2>&1
check "export --format c needs an existing folder for --out" grep -q "c/hop.h: cannot write: No such file or directory" "$tmp/cexport.txt"
mkdir -p "$tmp/c"
"$sigel" export "$tmp/t1" --best --format c --out "$tmp/c/hop.c" >"$tmp/cexport.txt"
check "export --format c says what it wrote" grep -q "^wrote .*/hop.c and .*/hop.h: hop_init, hop_step every 0.002 s" "$tmp/cexport.txt"
check "the C names its origin" grep -q "experiment \"tiny\" in .*: run [01], generation 2, individual" "$tmp/c/hop.h"
check "the C compiles as C99" gcc -std=c99 -Wall -Wextra -Werror -pedantic -c "$tmp/c/hop.c" -o "$tmp/c/hop.o"
grep -v '^#' "$tmp/best.txt" >"$tmp/c/best.txt"
mkdir -p "$tmp/c/file"
"$sigel" export "$tmp/c/best.txt" --experiment "$tmp/tiny.toml" --format c --out "$tmp/c/file/hop.c" >/dev/null
check "a program file exports the same code" cmp -s "$tmp/c/hop.c" "$tmp/c/file/hop.c"
"$sigel" export "$tmp/c/best.txt" --format c 2>"$tmp/err.txt"
check "a program file needs --experiment" grep -q "best.txt: a program file needs --experiment EXP" "$tmp/err.txt"
"$sigel" export "$tmp/t1" --format c --out "$tmp/c/hop.cc" 2>"$tmp/err.txt"
check "--out must be a .c file" grep -q "the C source must end in .c" "$tmp/err.txt"
"$sigel" export "$tmp/t1" --population --format c 2>"$tmp/err.txt"
check "--format c exports one program" grep -q "exports one program" "$tmp/err.txt"
# the best of an output folder evaluated again under the folder's own experiment, with its gait
"$sigel" eval "$tmp/t1" --best --gait >"$tmp/best-eval.txt"
check "eval --best gives the stored fitness again" grep -Eq "^fitness \(nice_walking\): (0\.0*[1-9][0-9]*) \(stored: \1\)$" "$tmp/best-eval.txt"
check "eval --gait describes the torso" grep -Eq "^gait over 0.30 s \([0-9]+ frames\): torso [+-][0-9.]+ m forward" "$tmp/best-eval.txt"
check "eval --gait prints the hopper's one limb" test "$(grep -Ec "^  [a-z0-9_]+ +(driven|passive|still) +on the ground" "$tmp/best-eval.txt")" -eq 1
"$sigel" eval "$tmp/t1" --best --run 1 --gait --json >"$tmp/best-eval.json"
check "eval --json carries the gait and the stored fitness" grep -q '"gait":{.*"limbs":\[{.*"driven":' "$tmp/best-eval.json"
check "eval --json --best carries the stored fitness" grep -q '"stored_fitness":' "$tmp/best-eval.json"
check "eval --json --best says where the individual is" grep -q '"best":{"folder":"[^"]*t1","generation":2,"individual":[0-9]*,"run":1}' "$tmp/best-eval.json"
"$sigel" eval "$tmp/t1" --best "$src/experiments/programs/oscillator.txt" 2>"$tmp/err.txt"
check "eval --best with a PROGRAM is refused" grep -q "give no PROGRAM" "$tmp/err.txt"
"$sigel" eval hopper 2>"$tmp/err.txt"
check "eval without a PROGRAM says what to give" grep -q "sigel eval ROBOT PROGRAM, or sigel eval DIR --best: no PROGRAM given" "$tmp/err.txt"
"$sigel" run "$tmp/tiny.toml" --out "$tmp/t1" --quiet 2>"$tmp/err.txt"
check "an used output folder is refused" grep -q "already holds an experiment's results" "$tmp/err.txt"
"$sigel" run "$tmp/tiny.toml" --out "$tmp/t1" --quiet --force --generations 1 >/dev/null
check "--force replaces" test "$("$sigel" status "$tmp/t1" | grep -c "generation 1/1")" -eq 2
# seeding a new experiment with half its population from a run's output folder
cat >"$tmp/seeded.toml" <<TOML
name = "seeded"
[robot]
model = "hopper"
[simulation]
duration = 0.3
[evolution]
population = 8
generations = 0
min_length = 5
max_length = 30
[init]
import = "t2"
import_fraction = 0.5
TOML
"$sigel" run "$tmp/seeded.toml" --out "$tmp/seeded" --quiet >/dev/null
"$sigel" export "$tmp/seeded" --population >"$tmp/seeded.txt"
check "imported programs fill half the slots" test "$(grep -c "origin import" "$tmp/seeded.txt")" -eq 4
check "export --population prints every slot" test "$(grep -c "^# individual:" "$tmp/seeded.txt")" -eq 8
printf '[robot]\nmodel = "hopper"\n[controller.instructions]\nMOVE = 1\n[evolution]\npopulation = 8\n[init]\nimport = "t2"\nimport_fraction = 0.5\n' >"$tmp/badimport.toml"
"$sigel" run "$tmp/badimport.toml" --out "$tmp/bi" --quiet 2>"$tmp/err.txt"
check "imports outside the language are refused" grep -q "init.import: .*program 1: program line .* is not allowed" "$tmp/err.txt"
"$sigel" status "$tmp" 2>"$tmp/err.txt"
check "status of a non-output folder is an error" grep -q "no sigel database here" "$tmp/err.txt"

# report: HTML with the curves, SVG and CSV beside it
mkdir -p "$tmp/rep"
"$sigel" report "$tmp/t1" "$tmp/seeded" --out "$tmp/rep/report.html" >/dev/null
check "report exits 0" test $? -eq 0
check "report has a chart per experiment and one comparing them" test "$(grep -c "<svg" "$tmp/rep/report.html")" -eq 3
check "the comparison chart names the first experiment" grep -q ">tiny (2 runs)</text>" "$tmp/rep/report-comparison.svg"
check "the comparison chart names the second experiment" grep -q ">seeded (1 run)</text>" "$tmp/rep/report-comparison.svg"
check "charts label their axes" grep -q ">generation</text>" "$tmp/rep/report-1.svg"
check "report shows both experiments' parameters" grep -q "<th>tiny</th><th>seeded</th>" "$tmp/rep/report.html"
check "report marks introns of the best program" grep -q "Best program" "$tmp/rep/report.html"
check "report writes the charts as SVG files" test -s "$tmp/rep/report-1.svg"
check "report writes the across-runs statistics (t1: generations 0-1, seeded: 0)" test "$(wc -l <"$tmp/rep/report-across-runs.csv")" -eq 4
check "across-runs CSV has mean and standard error columns" grep -q "^experiment,generation,runs,best_mean,best_se,mean_mean,mean_se$" "$tmp/rep/report-across-runs.csv"
"$sigel" report "$tmp/t1" "$tmp/seeded" --out "$tmp/rep/report.html" >"$tmp/rep/printed.txt"
check "report prints each experiment's best (mean ± SE) and its cost" grep -Eq "^tiny: [0-9]+ run\(s\), best [0-9.]+ ± [0-9.]+ \(mean ± SE\), reached in generation [0-9.]+ on average; [0-9]+ evaluations \([0-9.]+ % from the evaluation cache\)" "$tmp/rep/printed.txt"
check "report prints the Mann-Whitney test of the pair" grep -Eq "^tiny vs seeded: best .*, U = [0-9.]+, p = [0-9.]+ \(exact\); higher: " "$tmp/rep/printed.txt"
check "report writes the tests as CSV" test "$(wc -l <"$tmp/rep/report-tests.csv")" -eq 2
# one budget: runs cut at the same number of evaluations (each generation here makes at least 1)
"$sigel" report "$tmp/t1" "$tmp/seeded" --equal-evaluations --out "$tmp/rep/equal.html" >"$tmp/rep/equal.txt"
check "--equal-evaluations cuts at the fewest any run made (seeded: 8 in generation 0)" grep -q "^report: every run cut after the generation in which its evaluations reach 8$" "$tmp/rep/equal.txt"
check "--equal-evaluations keeps generation 0 of each experiment only" test "$(wc -l <"$tmp/rep/equal-across-runs.csv")" -eq 3
check "the report says it compares on one budget" grep -q "<b>One budget:</b> every run is cut after the generation in which its evaluations reach 8, " "$tmp/rep/equal.html"
"$sigel" report "$tmp/t1" --evaluations 8 --out "$tmp/rep/eight.html" >"$tmp/rep/eight.txt"
check "--evaluations 8 keeps generation 0 of t1's runs only" test "$(cut -d, -f3 "$tmp/rep/eight-runs.csv" | sort -u | tr '\n' ' ')" = "0 generation "
gen0_best=$(awk -F, '$1 == "tiny" && $3 == 0 { s += $4; n++ } END { printf "%.4f", s / n }' "$tmp/rep/report-runs.csv")
check "the cut report's best is the mean of the runs' best in generation 0" grep -q "^tiny: 2 run(s), best $gen0_best ± " "$tmp/rep/eight.txt"
"$sigel" report "$tmp/t1" "$tmp/seeded" --evaluations 9 --out "$tmp/rep/x.html" 2>"$tmp/err.txt"
check "a budget a run has not reached is refused, naming the run and the largest budget" grep -q "^sigel: error: --evaluations 9: $tmp/seeded: run 0 has made only 8 evaluations, .*(at most 8; " "$tmp/err.txt"
"$sigel" report "$tmp/t1" "$tmp/t1" --out "$tmp/rep/self.html" >"$tmp/rep/self.txt" 2>&1
check "a folder given twice is refused" grep -q "is the output folder .* again; give each folder once" "$tmp/rep/self.txt"
cp -r "$tmp/t1" "$tmp/t1-copy"
"$sigel" report "$tmp/t1" "$tmp/t1-copy" --out "$tmp/rep/same.html" >"$tmp/rep/same.txt"
check "two folders of one experiment are told apart in the comparison chart" grep -q ">tiny (2 runs), $tmp/t1-copy</text>" "$tmp/rep/same-comparison.svg"
check "an experiment against a copy of itself: U is half the pairs and p is 1" grep -Eq "^tiny vs tiny: .*, U = [0-9.]+, p = 1.0000 \(exact\); higher: neither$" "$tmp/rep/same.txt"

# the paper's experiment 5 end to end, seeded with half its population from a small experiment 1 run
sed 's|^import = .*|import = "'"$tmp"'/exp1"|' "$src/experiments/paper/exp5.toml" >"$tmp/exp5.toml"
"$sigel" run "$src/experiments/paper/exp1.toml" --out "$tmp/exp1" --runs 1 --population 8 --generations 1 --duration 0.2 --quiet >/dev/null
check "experiment 1 (small) runs" test $? -eq 0
"$sigel" run "$tmp/exp5.toml" --out "$tmp/exp5" --runs 1 --population 8 --generations 1 --duration 0.2 --quiet >"$tmp/exp5.txt"
check "experiment 5 (small) runs, seeded from experiment 1" grep -q "^run 0: best nice_walking" "$tmp/exp5.txt"
check "experiment 5 locks the stiff leg" grep -q 'lock_joints = \["leg1_shoulder", "leg1_knee", "leg1_ankle"\]' "$tmp/exp5/experiment.toml"
"$sigel" export "$tmp/exp5" --population --generation 0 >"$tmp/exp5pop.txt"
check "half of experiment 5's first population comes from experiment 1" test "$(grep -c "origin import" "$tmp/exp5pop.txt")" -eq 4

# the schedule's parallelism: more slots per tournament chain, more parallelism
"$sigel" bench schedule --generations 200 | tail -n 1 >"$tmp/sched.txt"
check "bench schedule last line" grep -Eq "^max_speedup: [0-9.]+$" "$tmp/sched.txt"
small=$("$sigel" bench schedule --generations 200 --population 100 | sed -n 's/^max_speedup: //p')
large=$("$sigel" bench schedule --generations 200 --population 1000 | sed -n 's/^max_speedup: //p')
check "a larger population can use more workers ($small < $large)" awk -v a="$small" -v b="$large" 'BEGIN { exit !(a < b) }'
# the virtual machine room: runs side by side keep more of 40 workers busy than one after another
"$sigel" bench schedule --runs 4 --workers 40 --generations 30 >"$tmp/room.txt"
check "bench schedule --workers last line" grep -Eq "^side_by_side_utilisation: [0-9.]+$" <(tail -n 1 "$tmp/room.txt")
# the check replays the real run's own evolution: every program it evaluated is met again
"$sigel" bench schedule --experiment "$src/experiments/quickstart.toml" --runs 2 --workers 2 --generations 2 \
  --sample 5 --duration 0.3 --check >"$tmp/sched-check.txt"
check "bench schedule --check replays every program" grep -Eq "^evaluations_measured: [1-9][0-9]* programs, .* \(0 not replayed\)$" "$tmp/sched-check.txt"
check "bench schedule --check predicts from the replay" grep -Eq "^replay_predicted_seconds: [0-9.]+ " "$tmp/sched-check.txt"
alone=$(sed -n 's/^one_after_another_utilisation: //p' "$tmp/room.txt")
together=$(sed -n 's/^side_by_side_utilisation: //p' "$tmp/room.txt")
check "side by side uses the workers better ($alone < $together)" awk -v a="$alone" -v b="$together" 'BEGIN { exit !(a < b && b <= 1) }'
# the evaluation cache changes no digest
"$sigel" bench evolve --cache compare --population 12 --generations 3 --duration 0.3 --threads 2 >"$tmp/cache.txt"
check "bench evolve --cache compare: same digests" grep -q "^digests_equal: true$" "$tmp/cache.txt"
check "bench evolve --cache compare last line" grep -Eq "^cache_speedup: [0-9.]+$" <(tail -n 1 "$tmp/cache.txt")

# usage errors exit 2, --help exits 0
"$sigel" vm run >/dev/null 2>&1
check "missing argument exits 2" test $? -eq 2
"$sigel" frobnicate >/dev/null 2>&1
check "unknown command exits 2" test $? -eq 2
"$sigel" --help >/dev/null
check "help exits 0" test $? -eq 0

finish sigel_cli
