#!/usr/bin/env bash
# The long fuzz run (docs/fuzzing.md): builds the fuzz targets with libFuzzer (the asan
# preset: clang, ASan + UBSan), writes the seed corpora, then runs each target for SECONDS
# (default 600), two at a time on this machine's two cores, and prints per target the
# executions, the coverage (edges and features), the corpus and any crash. Crash inputs are
# left in build/asan/fuzz/crash-<target>-*: each becomes a regression input in
# fuzz/regressions/<target>_fuzzer/ once fixed.
#   fuzz/run-fuzzers.sh [SECONDS] [TARGET...]     (targets: bvh device_log safetensors ...)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(bvh device_log safetensors config osc hydra polhemus usbmon http)
cmake --preset asan > /dev/null
cmake --build --preset asan -j"$(nproc)" --target fuzz_seed_corpus $(printf '%s_fuzzer ' "${targets[@]}")
build=build/asan/fuzz
runs="$build/long-run"
mkdir -p "$runs"
# The crashes of this run only: an earlier run's are kept in long-run/previous/.
mkdir -p "$runs/previous"
for t in "${targets[@]}"; do
  find "$build" -maxdepth 1 -name "crash-$t-*" -exec mv -t "$runs/previous/" {} +
done
"$build/fuzz_seed_corpus" "$build/corpus" "$PWD" > /dev/null
dict() {
  case "$1" in
    bvh) echo "-dict=fuzz/dictionaries/bvh.dict" ;;
    device_log) echo "-dict=fuzz/dictionaries/device_log.dict" ;;
    config) echo "-dict=fuzz/dictionaries/toml.dict" ;;
    osc) echo "-dict=fuzz/dictionaries/osc.dict" ;;
    http) echo "-dict=fuzz/dictionaries/http.dict" ;;
  esac
}
run_one() {
  local t="$1" regressions=()
  [ -d "fuzz/regressions/${t}_fuzzer" ] && regressions=("fuzz/regressions/${t}_fuzzer")
  # shellcheck disable=SC2046
  "$build/${t}_fuzzer" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/crash-$t-" $(dict "$t") "$build/corpus/${t}_fuzzer" "${regressions[@]}" \
    > "$runs/$t.log" 2>&1 || true
}
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$(nproc)" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait
printf '%-12s %14s %8s %8s %8s %s\n' target executions edges features corpus crashes
for t in "${targets[@]}"; do
  log="$runs/$t.log"
  execs="$(sed -n 's/^stat::number_of_executed_units: //p' "$log" | tail -1)"
  last="$(grep -E '^#[0-9]+' "$log" | tail -1 || true)"
  cov="$(echo "$last" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')"
  ft="$(echo "$last" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')"
  corp="$(echo "$last" | sed -n 's/.*corp: \([0-9]*\).*/\1/p')"
  crashes="$(find "$build" -maxdepth 1 -name "crash-$t-*" | wc -l)"
  printf '%-12s %14s %8s %8s %8s %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$crashes"
done
echo "logs: $runs/"
