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
# Serendipitous range extension on (off by default); only small sizes,
# since planning from scratch with it already stalls on 10 blocks (see
# docs/performance.md).
echo "### best-first, serendipity=true"
"$binary" "${common[@]}" --sizes 5,10 --strategies best-first/serendipity=true
# The default strategy as `ipem run` configures it, on every size.
echo "### best-first, defaults"
"$binary" "${common[@]}" --sizes 5,10,20,30,40,50 --strategies best-first
# The paper's depth-first strategy, on the smallest size only.
echo "### ipem"
"$binary" "${common[@]}" --sizes 5 --strategies ipem
