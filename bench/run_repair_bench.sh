#!/usr/bin/env bash
# Repair-latency benchmark: runs bench/repair_latency (built with the project
# when IPEM_BUILD_BENCH is on) in the configurations below, one after the
# other, and prints one Markdown report: every run, then one summary table
# (per family, strategy, size, effectors and event kind). bench/README.md
# says what the columns mean.
#
# Usage: bench/run_repair_bench.sh [--binary PATH] [--time-limit S] [--seeds K]
#                                  [--max-started N] [--extras] [--only REGEX]
#                                  [--out FILE] [--list]
#   --binary      the repair_latency program (default build/release/bench/repair_latency)
#   --time-limit  seconds per phase (initial plan, execution up to the event,
#                 repair, scratch); default 10
#   --seeds       seeds per size, effector count and event kind; default 3
#   --max-started at most N actions started before the event (default: up to
#                 half the initial plan's), which shortens the execution to it
#   --extras      also run the extra configurations (other strategies)
#   --only REGEX  only the configurations whose title matches (extended regex)
#   --out FILE    also write the report to FILE
#   --list        print the selected configurations and stop

set -euo pipefail

# ---- the configurations: title | set | repair_latency options ----
# `default` runs always, `extra` with --extras. Every event kind (move, fail,
# hang, partial) is run in each. The blocks families at the sizes the issue
# asks for; the logistics and depot families with 2 and 4 effectors, at the
# sizes today's planner plans within the limits.
configurations=(
  "arm, best-first|default|--families arm --sizes 5,10,20,30,50 --strategies best-first"
  "places, best-first|default|--families places --sizes 5,10,20,30,50 --strategies best-first"
  "logistics, best-first|default|--families logistics --sizes 5,10,20 --effectors 2,4 --strategies best-first"
  "depot, best-first|default|--families depot --sizes 5,10,20 --effectors 2,4 --strategies best-first"
  # Serendipitous range extension on (extend-range.serendipitous), for comparison.
  "blocks, best-first serendipity=true|extra|--families arm,places --sizes 5,10,20 --strategies best-first/serendipity=true"
  # The paper's depth-first strategy, on the smallest sizes only.
  "all families, ipem|extra|--sizes 5 --strategies ipem"
)

PROJECT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
binary="$PROJECT_ROOT/build/release/bench/repair_latency"
time_limit=10
seeds=3
max_started=""
extras=0
only=""
out=""
list=0
usage() { sed -n 2,21p "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
bad() { echo "run_repair_bench: $1" >&2; usage >&2; exit 2; }
while (($#)); do
  case "$1" in
    --binary | --time-limit | --seeds | --max-started | --only | --out)
      (($# >= 2)) || bad "missing value after $1"
      case "$1" in
        --binary) binary="$2" ;;
        --time-limit) time_limit="$2" ;;
        --seeds) seeds="$2" ;;
        --max-started) max_started="$2" ;;
        --only) only="$2" ;;
        --out) out="$2" ;;
      esac
      shift 2 ;;
    --extras) extras=1; shift ;;
    --list) list=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) bad "unknown option $1" ;;
  esac
done
[[ "$time_limit" =~ ^[0-9]+([.][0-9]+)?$ ]] && awk -v t="$time_limit" 'BEGIN { exit !(t > 0) }' ||
  bad "--time-limit wants a positive number of seconds, not '$time_limit'"
[[ "$seeds" =~ ^[1-9][0-9]*$ ]] || bad "--seeds wants a positive integer, not '$seeds'"
[[ -z "$max_started" || "$max_started" =~ ^[0-9]+$ ]] ||
  bad "--max-started wants a number of actions, not '$max_started'"
common=(--seeds "$seeds" --time-limit "$time_limit")
[[ -n "$max_started" ]] && common+=(--max-started "$max_started")

selected=()
for entry in "${configurations[@]}"; do
  IFS='|' read -r title set options <<<"$entry"
  [[ "$set" == default || $extras == 1 ]] || continue
  [[ -z "$only" || "$title" =~ $only ]] || continue
  selected+=("$entry")
done
((${#selected[@]})) || bad "no configuration selected"
if ((list)); then
  for entry in "${selected[@]}"; do
    IFS='|' read -r title set options <<<"$entry"
    echo "$title: repair_latency $options ${common[*]}"
  done
  exit 0
fi
[[ -x "$binary" ]] || { echo "run_repair_bench: no program at $binary (build target repair_latency)" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/repair-bench.XXXXXX")"
echo "run_repair_bench: work directory $work" >&2
started=$(date +%s)
index=0
for entry in "${selected[@]}"; do
  IFS='|' read -r title set options <<<"$entry"
  index=$((index + 1))
  echo "run_repair_bench: [$index/${#selected[@]}] $title" >&2
  read -r -a arguments <<<"$options"
  if ! "$binary" "${arguments[@]}" "${common[@]}" \
    >"$work/$index.md" 2> >(tee "$work/$index.err" >&2); then
    echo "run_repair_bench: repair_latency failed on '$title' (see $work/$index.err)" >&2
    exit 1
  fi
done
elapsed=$(($(date +%s) - started))

# The program prints its per-run table, then its summary table; the report
# joins each kind under one header.
report() {
  echo "## Repair latency, $(date -u +%Y-%m-%d), $(nproc) cores"
  echo
  echo "\`bench/run_repair_bench.sh ${common[*]}$( ((extras)) && echo " --extras")$([[ -n "$only" ]] && echo " --only '$only'")\`," \
    "$elapsed s in all; program: $binary"
  echo
  for entry in "${selected[@]}"; do
    IFS='|' read -r title set options <<<"$entry"
    echo "- $title: \`repair_latency $options ${common[*]}\`"
  done
  for part in 2 1; do
    echo
    ((part == 2)) && echo "### Summary" || echo "### Runs"
    echo
    local first=1
    for ((i = 1; i <= ${#selected[@]}; ++i)); do
      awk -v part="$part" -v header="$first" '
        /^\| family \|/ { table++ ; if (table == part && header) { print; getline; print }
                          else if (table == part) getline; next }
        table == part && /^\|/ { print }' "$work/$i.md"
      first=0
    done
  done
}
if [[ -n "$out" ]]; then report | tee "$out"; else report; fi
echo "run_repair_bench: done in $elapsed s; raw output in $work" >&2
