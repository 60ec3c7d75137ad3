#!/usr/bin/env bash
# Runs deployments/sim_world.yaml on a private DDS domain (loopback only, as every
# deployment by default) and checks that the simulator stepped in lock-step and the
# logger printed the segmenter's boxes of the simulated depth frames.
set -euo pipefail
ssg=$1
file=$2
domain=$((1 + $$ % 200))
log=$(mktemp)
trap 'rm -f "$log"' EXIT
set +e
"$ssg" run "$file" --domain "$domain" >"$log" 2>&1
rc=$?
set -e
cat "$log"
fail() { echo "run_sim_world_test: $*" >&2; exit 1; }
[ "$rc" -eq 0 ] || fail "ssg run exited with $rc"
grep -q "frame 5 " "$log" || fail "the logger did not print 5 frames"
# three_objects.yaml: box, water_bottle, red_box; every frame must find all three.
n=$(grep -c "): 3 object(s)" "$log" || true)
[ "$n" -eq 5 ] || fail "expected 5 frames with 3 objects, got $n"
grep -q "steps/s, real-time factor" "$log" || fail "the simulator did not report its steps"
echo "run_sim_world_test: ok"
