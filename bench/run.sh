#!/usr/bin/env bash
# Runs the pub/sub benchmark (framework against raw Cyclone) and prints the median
# framework/raw ratio of every case. See bench/README.md.
#
#   bench/run.sh <build_dir> [regex]
#
# Each run of a benchmark is a process of its own, and the repetitions are interleaved
# (repetition 1 of every benchmark, then repetition 2, ...), so that:
#  - the heap left by one benchmark (glibc's dynamic mmap/trim thresholds decide whether
#    a 2.6 MB sample costs ~1300 page faults) cannot change the next one's figures;
#  - the raw and framework runs of a case see the same load on a shared machine: they
#    run back to back, raw first in odd repetitions and framework first in even ones,
#    and the table shows the median of these paired ratios next to the ratio of medians.
# Results: <build_dir>/bench/pubsub.json, Google Benchmark's JSON with every run
# (run_type "iteration", repetition_index) and the medians computed here (run_type
# "aggregate", aggregate_name "median").
# REPETITIONS=5 by default; extra flags for the binary: BENCH_ARGS="...".
set -euo pipefail

build_dir=${1:?usage: bench/run.sh <build_dir> [regex]}
filter=${2:-.}
reps=${REPETITIONS:-5}
bin="$build_dir/bin/ssg_pubsub_bench"
out_dir="$build_dir/bench"
parts="$out_dir/pubsub.d"
[ -x "$bin" ] || { echo "run.sh: $bin not found: build it first (make build)" >&2; exit 1; }
mkdir -p "$out_dir"
rm -rf "$parts"
mkdir -p "$parts"

mapfile -t names < <("$bin" --benchmark_list_tests=true --benchmark_filter="$filter")
[ ${#names[@]} -gt 0 ] || { echo "run.sh: no benchmark matches '$filter'" >&2; exit 1; }
echo "run.sh: ${#names[@]} benchmarks x $reps repetitions, one process per run;" \
  "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

start=$(date +%s)
failed=0
for rep in $(seq 1 "$reps"); do
  printf 'repetition %d/%d ' "$rep" "$reps"
  order=("${names[@]}")
  if [ $((rep % 2)) -eq 0 ]; then
    order=()
    for ((k = ${#names[@]} - 1; k >= 0; k--)); do order+=("${names[k]}"); done
  fi
  i=0
  for name in "${order[@]}"; do
    i=$((i + 1))
    re=$(printf '%s' "$name" | sed 's/[][\.*^$+?(){}|]/\\&/g')
    part="$parts/r${rep}_$(printf '%02d' "$i")"
    # Every wait in the binary has a timeout; this bounds a run anyway.
    if ! timeout --kill-after=10 300 "$bin" \
        --benchmark_filter="^${re}\$" \
        --benchmark_out="$part.json" \
        --benchmark_out_format=json \
        ${BENCH_ARGS:-} >"$part.log" 2>&1; then
      failed=1
      printf '\nrun.sh: %s failed (repetition %d):\n' "$name" "$rep"
      tail -5 "$part.log"
    fi
    printf '.'
  done
  printf '\n'
done
echo "run.sh: $(($(date +%s) - start)) s; load average: $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$parts" "$out_dir/pubsub.json" "$reps" <<'EOF'
import glob, json, os, re, statistics, sys

parts_dir, out_path, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
merged, runs = None, []
for path in sorted(glob.glob(os.path.join(parts_dir, "*.json"))):
    rep = int(re.match(r"r(\d+)_", os.path.basename(path)).group(1))
    try:
        with open(path) as f:
            part = json.load(f)
    except (OSError, ValueError):
        continue  # a run that died before writing its JSON: reported above
    if merged is None:
        merged = {"context": dict(part["context"]), "benchmarks": []}
        merged["context"]["ssg_runner"] = "bench/run.sh: one process per run, interleaved"
    for b in part["benchmarks"]:
        b["repetition_index"] = rep - 1
        b["repetitions"] = reps
        runs.append(b)
if merged is None:
    sys.exit("run.sh: no results")

SKIP = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
        "iterations", "time_unit", "family_index", "per_family_instance_index",
        "error_occurred", "error_message", "aggregate_name", "aggregate_unit"}
by_name, errors = {}, []
for b in runs:
    if b.get("error_occurred"):
        errors.append("%s (repetition %d): %s" % (b["run_name"], b["repetition_index"] + 1,
                                                  b.get("error_message", "")))
        continue
    by_name.setdefault(b["run_name"], []).append(b)
medians = {}
for name, bs in by_name.items():
    agg = dict(bs[0])
    agg.update(name=name + "_median", run_type="aggregate", aggregate_name="median",
               aggregate_unit="time", repetitions=len(bs))
    agg.pop("repetition_index", None)
    for k, v in bs[0].items():
        if k not in SKIP and isinstance(v, (int, float)):
            agg[k] = statistics.median(b[k] for b in bs if k in b)
    medians[name] = agg
merged["benchmarks"] = runs + list(medians.values())
with open(out_path, "w") as f:
    json.dump(merged, f, indent=2)

def split(run_name):
    # BM_Latency/raw/same_process/12B/iterations:20000/manual_time
    kind, impl, placement, payload = re.sub(r"/iterations:\d+|/manual_time", "",
                                            run_name).split("/")
    return kind, impl, placement, payload

cases, table = [], {}
for name, agg in medians.items():
    kind, impl, placement, payload = split(name)
    key = (kind, placement, payload)
    if key not in cases:
        cases.append(key)
    table[key + (impl,)] = agg

def paired(kind, placement, payload, metric):
    """Median over repetitions of framework/raw of `metric` (runs of one repetition)."""
    def runs_of(impl):
        return {b["repetition_index"]: b for name, bs in by_name.items()
                for b in bs if split(name) == (kind, impl, placement, payload)}
    raw, fw = runs_of("raw"), runs_of("framework")
    ratios = [fw[i][metric] / raw[i][metric] for i in raw if i in fw and raw[i].get(metric)]
    if metric == "MB_per_s":
        ratios = [1 / r for r in ratios]
    return statistics.median(ratios) if ratios else float("nan")

print()
print("Medians of %d repetitions. ratio = framework / raw (> 1: the framework is slower);" % reps)
print("paired = median over repetitions of the ratio of the two back-to-back runs (less")
print("sensitive to a load that changes during the run). Latency: mean round trip (time)")
print("and median round trip (p50). Throughput: time per batch, and MB/s (ratio raw/framework).")
print()
header = ("case", "raw", "framework", "ratio", "paired", "raw p50|MB/s", "fw p50|MB/s",
          "ratio", "paired", "")
rows = []
for kind, placement, payload in cases:
    raw = table.get((kind, placement, payload, "raw"))
    fw = table.get((kind, placement, payload, "framework"))
    name = "%s/%s/%s" % (kind.replace("BM_", ""), placement, payload)
    if raw is None or fw is None:
        rows.append((name, "-", "-", "-", "-", "-", "-", "-", "-", "missing"))
        continue
    ratio = fw["real_time"] / raw["real_time"]
    pr = paired(kind, placement, payload, "real_time")
    if kind == "BM_Latency":
        r2, f2 = raw["p50_us"], fw["p50_us"]
        ratio2, s2r, s2f = f2 / r2, "%.4g us" % r2, "%.4g us" % f2
        pr2 = paired(kind, placement, payload, "p50_us")
    else:
        r2, f2 = raw["MB_per_s"], fw["MB_per_s"]
        ratio2, s2r, s2f = r2 / f2, "%.4g" % r2, "%.4g" % f2
        pr2 = paired(kind, placement, payload, "MB_per_s")
    flag = "> 1.10" if max(pr, pr2) > 1.10 else ""
    rows.append((name, "%.4g %s" % (raw["real_time"], raw["time_unit"]),
                 "%.4g %s" % (fw["real_time"], fw["time_unit"]), "%.3f" % ratio, "%.3f" % pr,
                 s2r, s2f, "%.3f" % ratio2, "%.3f" % pr2, flag))
widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()
print(line(header))
print(line(["-" * w for w in widths]))
for r in rows:
    print(line(r))
print()
if errors:
    print("FAILED runs:")
    for e in errors:
        print("  " + e)
print("JSON: %s" % out_path)
sys.exit(1 if errors else 0)
EOF
status=$?
[ "$failed" -eq 0 ] || exit 1
exit $status
