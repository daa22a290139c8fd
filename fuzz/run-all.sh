#!/bin/sh
# Run every fuzz target one after another (the runs of docs/benchmarks.md, "Fuzzing runs").
# Usage: fuzz/run-all.sh [runs] [seconds per target]; needs `cargo +nightly fuzz build -s none` first.
set -u
cd "$(dirname "$0")"
RUNS=${1:-10000000}
SECS=${2:-0}
BIN=target/x86_64-unknown-linux-gnu/release
python3 seeds.py > /dev/null
for t in archive trajectory_tum trajectory_kitti trajectory_euroc datasets_manifest \
         algorithms_manifest vocabulary calibration recording; do
  # Archives and recordings need room; manifests and the text readers are fuzzed at
  # 8 KiB (the seeds include one small manifest per top-level entry; libFuzzer cuts
  # longer seeds to the limit). At 64 KiB the manifest targets ran 2.1x slower.
  case $t in
    archive|recording) len=65536 ;;
    *) len=8192 ;;
  esac
  mkdir -p "artifacts/$t" logs
  if [ "$t" = archive ]; then s=$((SECS * 2)); else s=$SECS; fi
  nice -n 15 "$BIN/$t" -runs="$RUNS" -max_total_time="$s" -max_len="$len" -timeout=10 \
      -rss_limit_mb=2048 -artifact_prefix="artifacts/$t/" -print_final_stats=1 \
      "corpus/$t" > "logs/$t.log" 2>&1
  echo "$t rc=$? $(grep -E '^stat::number_of_executed_units' "logs/$t.log")"
done
