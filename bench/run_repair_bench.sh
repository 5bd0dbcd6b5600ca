#!/usr/bin/env bash
# Repair-latency benchmark: runs bench/repair_latency (built with the project
# when IPEM_BUILD_BENCH is on) in the configurations docs/performance.md
# reports, one after the other, and prints their Markdown tables.
#
# Usage: bench/run_repair_bench.sh [--binary PATH] [--time-limit S] [--seeds K]
#   --binary      the repair_latency program (default build/release/bench/repair_latency)
#   --time-limit  seconds per phase (initial plan, repair, scratch); default 60
#   --seeds       seeds per size; default 3

set -euo pipefail

PROJECT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
binary="$PROJECT_ROOT/build/release/bench/repair_latency"
time_limit=60
seeds=3
while (($#)); do
  case "$1" in
    --binary) binary="$2"; shift 2 ;;
    --time-limit) time_limit="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    -h | --help) sed -n 2,10p "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "run_repair_bench: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -x "$binary" ]] || { echo "run_repair_bench: no program at $binary (build target repair_latency)" >&2; exit 2; }

common=(--seeds "$seeds" --time-limit "$time_limit")
echo "## $(date -u +%Y-%m-%d), $(nproc) cores"
# The default strategy as `ipem run` configures it: the competitions' arm
# domain from 5 to 50 blocks, the paper's indexed places where its ground
# actions (N³) keep it in reach.
echo "### best-first, defaults"
"$binary" "${common[@]}" --families arm --sizes 5,10,20,30,40,50 --strategies best-first
"$binary" "${common[@]}" --families places --sizes 5,10,20 --strategies best-first
# Serendipitous extension on (extend-range.serendipitous), for comparison.
echo "### best-first, serendipity=true"
"$binary" "${common[@]}" --families arm,places --sizes 5,10,20 --strategies best-first/serendipity=true
# The paper's depth-first strategy, on the smallest size only.
echo "### ipem"
"$binary" "${common[@]}" --families places --sizes 5 --strategies ipem
