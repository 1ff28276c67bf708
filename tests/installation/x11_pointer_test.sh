#!/usr/bin/env bash
# The template window's own event path: under a virtual X server (Xvfb), the real X pointer
# (xdotool, through XTest) strikes along the linen's central line and points into the
# gallery map; state.json must show the peel fraction and the eye of those places.
# Usage: x11_pointer_test.sh RTB
set -euo pipefail
rtb=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/drive.sh" <<'DRIVE'
set -euo pipefail
rtb=$1 work=$2
"$rtb" installation --size 320x240 --seconds 6 --dump "$work/dump" >"$work/out" 2>"$work/err" &
pid=$!
# The template window: 3 px a millimetre, 891 x 630, origin top-left (no window manager moves
# or resizes it); sheet millimetres (origin bottom-left, y up) to window pixels.
wid=$(timeout 60 xdotool search --sync --onlyvisible --name "rtb installation: template" | head -n 1)
px() { /usr/bin/python3 -c "print(round($1 * 3), round((210 - $2) * 3))"; }
move() { read -r x y < <(px "$1" "$2"); xdotool mousemove --sync --window "$wid" "$x" "$y"; }
sleep 1
# A stroke 4 mm beside the linen's line, (32, 40) -> (32, 170), from 10 % to 80 %.
move 36 53
xdotool mousedown 1
for y in 60 75 90 105 120 135 144; do
  move 36 "$y"
  sleep 0.05
done
xdotool mouseup 1
sleep 0.3
# A hit in the gallery map (centre (237, 118), 0.075 m a mm): 3 m east of the table, ring 4.
move $((237 + 40)) 118
xdotool click 1
sleep 0.3
wait "$pid"
DRIVE
xvfb-run -a -s "-screen 0 1600x1000x24" bash "$work/drive.sh" "$rtb" "$work" || {
  echo "x11 pointer test: the run failed"; cat "$work/err" 2>/dev/null; exit 1; }
/usr/bin/python3 - "$work/dump/state.json" <<'CHECK'
import json, sys
s = json.load(open(sys.argv[1]))
peel, eye = s["peel"]["linen"], s["eye"]
print(f"x11 pointer test: linen peel {peel:.4f} (want 0.8), eye {eye} (want [3.0, 0, 3.8]), "
      f"{s['frames']} frames")
# One pixel is 1/3 mm: 0.0026 of the line, 0.025 m in the theatre.
ok = abs(peel - 0.8) < 0.005 and abs(eye[0] - 3.0) < 0.03 and abs(eye[1]) < 0.03 and eye[2] == 3.8
sys.exit(0 if ok else 1)
CHECK
