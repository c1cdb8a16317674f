#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz/ and runs each for a while.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 60 s; both targets)
# Inputs the fuzzer finds interesting accumulate in build-fuzz/corpus-TARGET (seeded from
# tests/fuzz/corpus/); a crash is saved as build-fuzz/crash-* and makes the script fail.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_mesh_loader fuzz_graph_loader)

scripts/build-sanitized.sh "${targets[@]}"

for t in "${targets[@]}"; do
  seeds="tests/fuzz/corpus/${t#fuzz_}"
  seeds="${seeds%_loader}"
  corpus="build-fuzz/corpus-$t"
  mkdir -p "$corpus"
  echo "fuzz: $t for ${seconds} s (corpus $corpus, seeds $seeds)"
  # -timeout: an input taking over 10 s counts as a hang; -rss_limit_mb: one over 2 GiB as a leak.
  log="build-fuzz/$t.log"
  if ! build-fuzz/"$t" "$corpus" "$seeds" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix=build-fuzz/ -print_final_stats=1 >"$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz: $t found a failure (see build-fuzz/crash-* and $log)"
    exit 1
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb)|Done [0-9]+ runs" "$log" || tail -n 5 "$log"
done
