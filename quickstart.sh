#!/usr/bin/env bash
# ttlab quick start. Installs what is missing (Debian 12 packages), builds, then
#   ./quickstart.sh run    runs the main job on the embedded default config (results in results/quickstart)
#   ./quickstart.sh test   runs every test with ctest (under CI=true also an ASan+UBSan build of the
#                          unit tests and a chosen set of experiment tests, a TSan build of the
#                          harness's --jobs tests, and each libFuzzer target for TTLAB_FUZZ_SECONDS,
#                          default 20, on its corpus)
set -euo pipefail
cd "$(dirname "$0")"

packages=(build-essential cmake git ccache libmujoco-dev libosmesa6-dev libopencv-dev libeigen3-dev
  libyaml-cpp-dev libbenchmark-dev libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev
  libtorch-dev gnuplot-nox libopenblas0-openmp libqhull-dev slurm-wlm munge clang libclang-rt-14-dev)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "quickstart: installing ${missing[*]}" >&2
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq "${missing[@]}"
}

jobs=$(nproc)
# Relative paths in ccache's hashes: a fresh clone elsewhere reuses the objects of an earlier build.
export CCACHE_BASEDIR="$PWD"
configure() {  # configure DIR [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
}
build() {  # build DIR [cmake args...]
  configure "$@"
  cmake --build "$1" -j "$jobs"
}

# libFuzzer targets (tests/fuzz/): a clang build whose LibTorch half comes from build/ (see
# CMakeLists.txt, TTLAB_FUZZ). Each target runs for a fixed time on a copy of its committed corpus;
# a crash, hang or sanitizer report fails the stage and leaves the input in build-fuzz/findings/.
fuzz() {
  local seconds=${TTLAB_FUZZ_SECONDS:-20}
  CC=clang CXX=clang++ configure build-fuzz -DTTLAB_FUZZ=ON \
    -DTTLAB_FUZZ_NN_LIBRARY="$PWD/build/libttlab_nn.a"
  cmake --build build-fuzz -j "$jobs" --target fuzz_targets
  mkdir -p build-fuzz/findings
  for corpus in tests/fuzz/corpus/*/; do
    local target
    target=$(basename "$corpus")
    rm -rf "build-fuzz/corpus/$target" && mkdir -p "build-fuzz/corpus/$target"
    cp "$corpus"* "build-fuzz/corpus/$target/"
    echo "quickstart: fuzzing $target for ${seconds} s" >&2
    ASAN_OPTIONS=detect_leaks=0 "build-fuzz/bin/${target}_fuzz" -max_total_time="$seconds" \
      -timeout=20 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/findings/${target}-" "build-fuzz/corpus/$target" \
      2>"build-fuzz/findings/$target.log" || { tail -30 "build-fuzz/findings/$target.log"; exit 1; }
    grep -E '^stat::number_of_executed_units' "build-fuzz/findings/$target.log" >&2 || true
  done
}

# The experiment tests the sanitizer build runs besides the unit tests: the configs and the
# harness, the CLI through the binary (every command's small case, interrupts, kill and resume)
# and a small run of the simulated and rendered experiments. The others repeat these paths at
# larger sizes, which under ASan would cost more than CI has.
asan_experiment_tests='^(ConfigTest|ConfigTreeTest|ParamsTest|HarnessTest|JsonIntegerTest|ShardTest|AtomicFileTest|CsvTest|CliTest|ShardCli|RecordCli|RenderCliTest|ForecastCliTest|PrompCliTest|VisionTriangulateCliTest|Interrupt|GunLanding)\.'

# AddressSanitizer + UndefinedBehaviorSanitizer over the unit tests and the experiment tests
# above (with the ttlab binary and its modules), then ThreadSanitizer over the harness's thread
# pool (--jobs) in a build of its own.
sanitizers() {
  configure build-asan -DCMAKE_BUILD_TYPE=Debug -DTTLAB_SANITIZE=ON
  cmake --build build-asan -j "$jobs" --target unit_tests experiments_tests
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "$jobs" \
    --timeout 1500 -L '^(core|nn|vision|sim|policies)$')
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "$jobs" \
    --timeout 1500 -L '^experiments$' -R "$asan_experiment_tests")
  configure build-tsan -DCMAKE_BUILD_TYPE=Debug -DTTLAB_TSAN=ON
  cmake --build build-tsan -j "$jobs" --target harness_tsan_tests
  (cd build-tsan && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure -j "$jobs" \
    --timeout 1500 -L '^tsan$')
}

cmd=${1:-}
case "$cmd" in
  run)
    shift
    install_missing
    build build
    exec build/bin/ttlab run --out results/quickstart --jobs "$jobs" "$@"
    ;;
  test)
    install_missing
    build build
    (cd build && ctest --output-on-failure -j "$jobs" --timeout 1500)
    if [ "${CI:-}" = "true" ] || [ "${TTLAB_SANITIZE:-}" = "1" ]; then
      sanitizers
      fuzz
    fi
    ;;
  *)
    echo "usage: ./quickstart.sh run|test" >&2
    exit 2
    ;;
esac
