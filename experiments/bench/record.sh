#!/usr/bin/env bash
# Records benchmark results for the docs: runs build/bin/<area>_bench with 5 repetitions and
# writes Google Benchmark JSON (every repetition, plus the machine in its context block) to
# experiments/results/bench/<area>_bench.json; `ttlab docs` turns it into the tables of the
# folders' README.md files (medians of the repetitions).
#
#   experiments/bench/record.sh [AREA_bench ...] [-- extra benchmark flags]
#   experiments/bench/record.sh promp_bench vision_bench
#   experiments/bench/record.sh vision_bench -- --benchmark_filter=BM_Consensus
#
# Without areas it records every build/bin/*_bench. Run it on a machine with free cores: the
# numbers are wall and CPU time, and other processes inflate them.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${TTLAB_BUILD_DIR:-$root/build}/bin"
out="$root/experiments/results/bench"

areas=()
extra=()
while (($#)); do
  if [[ "$1" == "--" ]]; then shift; extra=("$@"); break; fi
  areas+=("$1"); shift
done
if ((${#areas[@]} == 0)); then
  for b in "$bin"/*_bench; do areas+=("$(basename "$b")"); done
fi

commit="$(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)"
if [[ "$commit" != unknown && -n "$(git -C "$root" status --porcelain --untracked-files=no)" ]]; then
  commit="$commit+dirty"
fi
cpu="$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
json_string() { printf '"%s"' "$(printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g')"; }

mkdir -p "$out"
for area in "${areas[@]}"; do
  [[ -x "$bin/$area" ]] || { echo "record.sh: no $bin/$area (build it first)" >&2; exit 2; }
  flags=(--benchmark_repetitions=5 --benchmark_display_aggregates_only=true "${extra[@]}")
  command="build/bin/$area ${flags[*]}"
  echo "== $command" >&2
  nice "$bin/$area" "${flags[@]}" \
    --benchmark_out="$out/$area.json.tmp" --benchmark_out_format=json
  # The command, commit and CPU model join Google Benchmark's own context block (its
  # --benchmark_context flag cannot carry values with '=' or ',').
  context="    \"command\": $(json_string "$command"),\n    \"git_commit\": $(json_string "$commit"),"
  context="$context\n    \"cpu_model\": $(json_string "$cpu"),"
  sed -i "0,/^  \"context\": {\$/s//  \"context\": {\n${context//\//\\/}/" "$out/$area.json.tmp"
  mv "$out/$area.json.tmp" "$out/$area.json"
done
echo "record.sh: wrote ${areas[*]} into $out; run \`build/bin/ttlab docs\` to update the READMEs" >&2
