#!/usr/bin/env bash
# Start-up time of the `ttlab` binary: medians of `ttlab --help` and
# `ttlab validate configs/table_2_3.yaml` over repeated runs (hyperfine, after warm-up runs), and
# the number of shared libraries the binary loads. Targets: --help <= 50 ms, validate <= 100 ms
# on an idle machine (the machine's load is printed with the numbers, since it moves them).
#
#   experiments/bench/cli_startup.sh [TTLAB_BINARY] [RUNS]    (defaults: build/bin/ttlab, 15)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/bin/ttlab}
runs=${2:-15}
command -v hyperfine >/dev/null || { echo "cli_startup.sh: needs hyperfine" >&2; exit 1; }
[[ -x $bin ]] || { echo "cli_startup.sh: no binary $bin" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "binary: $bin ($(ldd "$bin" | wc -l) shared libraries at start-up)"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
hyperfine --style none --warmup 3 --runs "$runs" --export-json "$out/times.json" \
  -n help "$bin --help" \
  -n validate "$bin validate configs/table_2_3.yaml" >/dev/null
python3 - "$out/times.json" "$runs" <<'PY'
import json, sys
for r in json.load(open(sys.argv[1]))["results"]:
    print(f"{r['command']:>9}: median {1e3 * r['median']:7.1f} ms  "
          f"(min {1e3 * r['min']:.1f}, max {1e3 * r['max']:.1f}; {len(r['times'])} runs)")
PY
