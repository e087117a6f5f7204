#!/usr/bin/env bash
# sigel render end to end: MP4 (frames and duration as ffprobe reads them), GIF and PNG (pixels
# not blank, two moments of a gait differ) on the built-in quadruped and on a mesh model from
# ../shared/models (skipped where that folder is absent), the best of an output folder, the same
# fitness as sigel eval, and clear errors for bad input and for a machine without ffmpeg or EGL.
# Usage: render_test.sh PATH/TO/sigel SOURCE_DIR
set -uo pipefail
# shellcheck source=tests/apps/lib.sh
source "$(dirname "$0")/lib.sh"
sigel="$1"
src="$2"
osc="$src/experiments/programs/oscillator.txt"
a1="$src/../shared/models/menagerie_unitree_a1/scene.xml"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# KEY=VALUE lines of the first video stream and the container
probe() {
  ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=codec_name,pix_fmt,width,height,nb_read_frames -show_entries format=duration \
    -of default=nw=1 "$1"
}
# the grey level's variance over a picture's pixels: 0 for a blank one
variance() {
  ffmpeg -v error -i "$1" -f rawvideo -pix_fmt gray - | od -An -v -tu1 |
    awk '{ for (i = 1; i <= NF; i++) { s += $i; q += $i * $i; n++ } } END { m = s / n; printf "%d\n", q / n - m * m }'
}
# bytes that differ between two pictures of the same size
differing() {
  ffmpeg -v error -i "$1" -f rawvideo -pix_fmt rgb24 "$tmp/a.raw" -y
  ffmpeg -v error -i "$2" -f rawvideo -pix_fmt rgb24 "$tmp/b.raw" -y
  cmp -l "$tmp/a.raw" "$tmp/b.raw" | wc -l
}
# `sigel render` fails (exit 1) with MESSAGE on stderr
fails_with() {
  local message="$1"
  shift
  "$@" >/dev/null 2>"$tmp/err.txt"
  local rc=$?
  if [ $rc -ne 1 ]; then
    echo "exit status $rc, not 1: $*" >&2
    return 1
  fi
  grep -qF -- "$message" "$tmp/err.txt" || { echo "stderr lacks \"$message\":" >&2; cat "$tmp/err.txt" >&2; return 1; }
}

small=(--width 160 --height 120 --fps 10)

# --- the built-in quadruped --------------------------------------------------------
"$sigel" render quadruped "$osc" --duration 2 "${small[@]}" --out "$tmp/q.mp4" >"$tmp/mp4.txt"
check "mp4: exits 0" test $? -eq 0
probe "$tmp/q.mp4" >"$tmp/q.probe"
check "mp4: H.264" grep -qx "codec_name=h264" "$tmp/q.probe"
check "mp4: yuv420p" grep -qx "pix_fmt=yuv420p" "$tmp/q.probe"
check "mp4: 160x120" grep -qx "width=160" "$tmp/q.probe"
check "mp4: 20 frames (2 s at 10 fps)" grep -qx "nb_read_frames=20" "$tmp/q.probe"
check "mp4: lasts 2 s" grep -qx "duration=2.000000" "$tmp/q.probe"
check "mp4: the index comes first (+faststart)" grep -q moov <(head -c 100 "$tmp/q.mp4")
check "mp4: the command says what it wrote" grep -q "^wrote $tmp/q.mp4: 20 frames, 160x120, 10 fps, 2.00 s" "$tmp/mp4.txt"

# rendering does not change the episode: the fitness of sigel eval
"$sigel" eval quadruped "$osc" --duration 2 >"$tmp/eval.txt"
check "mp4: the same fitness as sigel eval" \
  test "$(grep '^fitness' "$tmp/eval.txt")" = "$(grep '^fitness' "$tmp/mp4.txt")"
check "mp4: the same distance as sigel eval" \
  test "$(grep '^distance' "$tmp/eval.txt")" = "$(grep '^distance' "$tmp/mp4.txt")"

"$sigel" render quadruped "$osc" --duration 1 --width 80 --height 60 --fps 10 --out "$tmp/q.gif" >/dev/null
check "gif: exits 0" test $? -eq 0
probe "$tmp/q.gif" >"$tmp/gif.probe"
check "gif: a GIF" grep -qx "codec_name=gif" "$tmp/gif.probe"
check "gif: 10 frames" grep -qx "nb_read_frames=10" "$tmp/gif.probe"

"$sigel" render quadruped "$osc" --duration 4 "${small[@]}" --out "$tmp/early.png" --time 0.5 >/dev/null
check "png: exits 0" test $? -eq 0
"$sigel" render quadruped "$osc" --duration 4 "${small[@]}" --out "$tmp/late.png" --time 3.5 >/dev/null
probe "$tmp/early.png" >"$tmp/png.probe"
check "png: a PNG" grep -qx "codec_name=png" "$tmp/png.probe"
check "png: 160 wide" grep -qx "width=160" "$tmp/png.probe"
check "png: not blank" test "$(variance "$tmp/early.png")" -gt 300
check "png: two moments of the gait differ" test "$(differing "$tmp/early.png" "$tmp/late.png")" -gt 2000
"$sigel" render quadruped "$osc" --duration 4 "${small[@]}" --out "$tmp/fixed.png" --time 3.5 --camera fixed >/dev/null
check "png: the fixed camera sees it otherwise" test "$(differing "$tmp/late.png" "$tmp/fixed.png")" -gt 2000

# --- the best of an output folder ---------------------------------------------------------
cat >"$tmp/tiny.toml" <<'TOML'
name = "tiny"
runs = 1
[robot]
model = "quadruped"
[simulation]
duration = 1.0
[evolution]
population = 8
generations = 2
min_length = 5
max_length = 30
TOML
"$sigel" run "$tmp/tiny.toml" --out "$tmp/tiny" --threads 2 --quiet >/dev/null
"$sigel" render "$tmp/tiny" --best --width 64 --height 48 --fps 10 >"$tmp/best.txt"
check "best: exits 0" test $? -eq 0
check "best: writes DIR/best.mp4" test -s "$tmp/tiny/best.mp4"
check "best: names the individual" grep -q "best of $tmp/tiny: run 0, generation 2, individual" "$tmp/best.txt"
check "best: the stored fitness again" \
  grep -Eq '^fitness \(nice_walking\): ([0-9.]+) \(stored: \1\)$' "$tmp/best.txt"
check "best: 10 frames" grep -qx "nb_read_frames=10" <(probe "$tmp/tiny/best.mp4")

# --- a mesh model ------------------------------------------------------------------------
if [ -f "$a1" ]; then
  "$sigel" render "$a1" "$osc" --duration 1 "${small[@]}" --out "$tmp/a1.mp4" >/dev/null
  check "mesh model mp4: exits 0" test $? -eq 0
  check "mesh model mp4: 10 frames" grep -qx "nb_read_frames=10" <(probe "$tmp/a1.mp4")
  "$sigel" render "$a1" "$osc" --duration 1 "${small[@]}" --out "$tmp/a1.png" >/dev/null
  check "mesh model png: not blank" test "$(variance "$tmp/a1.png")" -gt 300
else
  echo "SKIP: no shared models at $a1: the mesh model's render is not tested"
fi

# --- bad input and a machine without ffmpeg or EGL ---------------------------------------------
out=(--out "$tmp/x.mp4")
check "unknown robot" fails_with "nosuchrobot" "$sigel" render nosuchrobot "$osc" "${out[@]}"
printf 'ADD 1,2\nFLY 3\n' >"$tmp/broken.txt"
check "broken program: file and line" fails_with "$tmp/broken.txt:2:" "$sigel" render quadruped "$tmp/broken.txt" "${out[@]}"
check "no program" fails_with "no PROGRAM given" "$sigel" render quadruped "${out[@]}"
check "no --out" fails_with "--out FILE.mp4|.gif|.png is required" "$sigel" render quadruped "$osc"
check "bad size" fails_with "--width 0 --height 120" "$sigel" render quadruped "$osc" --width 0 --height 120 "${out[@]}"
check "odd mp4 size" fails_with "needs even sides" "$sigel" render quadruped "$osc" --width 161 --height 120 "${out[@]}"
check "bad format" fails_with "--out $tmp/x.avi: unknown format" "$sigel" render quadruped "$osc" --out "$tmp/x.avi"
check "bad camera" fails_with "--camera orbit" "$sigel" render quadruped "$osc" --camera orbit "${out[@]}"
check "--time on a video" fails_with "--time" "$sigel" render quadruped "$osc" --time 1 "${out[@]}"
check "missing folder" fails_with "does not exist" "$sigel" render quadruped "$osc" --out "$tmp/no/such/x.mp4"
check "--best on no output folder" fails_with "$tmp/nothing" "$sigel" render "$tmp/nothing" --best
check "no ffmpeg" fails_with "ffmpeg not found on PATH" env PATH=/nonexistent "$sigel" render quadruped "$osc" "${out[@]}"
check "no EGL driver" fails_with "cannot render off screen" \
  env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json "$sigel" render quadruped "$osc" "${out[@]}"
check "nothing written on failure" test ! -e "$tmp/x.mp4"

finish render
