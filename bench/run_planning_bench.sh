#!/usr/bin/env bash
# Planning benchmark harness: runs `ipem plan` on a suite of IPC problems,
# checks every plan it writes with `ipem validate` (and with the
# competition's own validator when one is on the PATH), and prints one
# Markdown table row per problem plus a summary line.
#
# Bash and coreutils only (timeout, mktemp, date, sort) plus awk: a minimal
# Debian 12 has no python3, and the harness must run wherever ipem builds.
# Usage and the meaning of every column: bench/README.md, or --help.

set -uo pipefail

if ((BASH_VERSINFO[0] < 4 || (BASH_VERSINFO[0] == 4 && BASH_VERSINFO[1] < 3))); then
  echo "run_planning_bench: needs bash 4.3 or newer (for 'wait -n')" >&2
  exit 2
fi

readonly PROGRAM=run_planning_bench
PROJECT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
readonly PROJECT_ROOT
# Seconds the guard adds to the planner's own limit: enough for parsing,
# grounding and writing the plan, short enough that a hung run costs little.
readonly GUARD_MARGIN=10

usage() {
  cat <<EOF
Usage: bench/run_planning_bench.sh [options]

Runs 'ipem plan' on every problem of a benchmark suite, validates each plan it
writes with 'ipem validate' and, when one is on the PATH, with the
competition's validator (VAL's 'Validate' for PDDL, the IPC 2020 verifier
'pandaPIparser --verify' for HDDL), and prints a Markdown table (problem,
solved, status, valid, external, time, wall, plan length, plans expanded, peak
memory) and a summary line. Progress goes to stderr; each run's command,
stderr and plan are kept in a work directory (mktemp -d) whose path is
printed.

Options:
  --ipem PATH          the ipem binary (default: build/release/bin/ipem)
  --benchmarks DIR     the benchmarks folder (default: ../shared/benchmarks
                       beside the project root)
  --time-limit S       the planner's --time-limit per problem (default 60);
                       a run still alive S+${GUARD_MARGIN} s after its start is killed
  --strategy NAME      pass --strategy NAME (default: the planner's default)
  --threads N          pass --threads N (default: the planner's default)
  --plan-arg ARG       pass ARG on to 'ipem plan'; repeatable
                       (e.g. --plan-arg=--strategy-option=K=V)
  --all                every problem file of every folder, not the default suite
  --only REGEX         keep only problems whose name (e.g. pddl/gripper/prob01)
                       matches the extended regular expression REGEX
  --jobs N             run N problems at once (default 1); times get noisier
  --out FILE           also write the report to FILE
  --list               print the selected problems and exit without running
  -h, --help           show this help

Exit status: 0 after a completed run (whatever the planner solved) or when the
benchmarks folder is absent; 2 on bad options or a missing ipem binary.
EOF
}

die() {
  echo "$PROGRAM: $*" >&2
  exit 2
}

note() { echo "$PROGRAM: $*" >&2; }

ipem="$PROJECT_ROOT/build/release/bin/ipem"
benchmarks="$PROJECT_ROOT/../shared/benchmarks"
time_limit=60
strategy=""
threads=""
plan_args=()
run_all=0
only=""
jobs=1
out=""
list_only=0

# Accepts "--opt VALUE" and "--opt=VALUE"; sets option_value and how many
# words the option used.
take_value() {
  local arg="$1" next="${2-}" has_next="$3"
  if [[ "$arg" == *=* ]]; then
    option_value="${arg#*=}"
    option_words=1
  elif ((has_next)); then
    option_value="$next"
    option_words=2
  else
    die "${arg%%=*} needs a value"
  fi
}

while (($# > 0)); do
  arg="$1"
  option_words=1
  case "${arg%%=*}" in
    --ipem | --benchmarks | --time-limit | --strategy | --threads | --plan-arg | --only | --jobs | --out)
      take_value "$arg" "${2-}" "$(($# > 1))"
      case "${arg%%=*}" in
        --ipem) ipem="$option_value" ;;
        --benchmarks) benchmarks="$option_value" ;;
        --time-limit) time_limit="$option_value" ;;
        --strategy) strategy="$option_value" ;;
        --threads) threads="$option_value" ;;
        --plan-arg) plan_args+=("$option_value") ;;
        --only) only="$option_value" ;;
        --jobs) jobs="$option_value" ;;
        --out) out="$option_value" ;;
      esac
      ;;
    --all) run_all=1 ;;
    --list) list_only=1 ;;
    -h | --help)
      usage
      exit 0
      ;;
    *) die "unknown argument '$arg' (see --help)" ;;
  esac
  shift "$option_words"
done

if ! [[ "$time_limit" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
  ! awk -v t="$time_limit" 'BEGIN { exit !(t > 0) }'; then
  die "--time-limit needs a positive number of seconds, not '$time_limit'"
fi
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs needs a positive integer, not '$jobs'"
[[ -z "$threads" || "$threads" =~ ^[1-9][0-9]*$ ]] ||
  die "--threads needs a positive integer, not '$threads'"
if [[ -n "$only" ]]; then
  # [[ =~ ]] returns 2 for a malformed expression: say so instead of
  # silently selecting nothing.
  [[ "" =~ $only ]]
  (($? != 2)) || die "--only: '$only' is not a valid extended regular expression"
fi

if [[ ! -d "$benchmarks" ]]; then
  echo "$PROGRAM: no benchmarks folder at '$benchmarks'; nothing to run." \
    "Pass --benchmarks DIR to point at the IPC problems (see bench/README.md)."
  exit 0
fi
benchmarks="$(cd "$benchmarks" && pwd)"

# ---------------------------------------------------------------------------
# Suite selection: one "FOLDER STEM" line per problem, FOLDER relative to the
# benchmarks folder and STEM the problem file name without its extension.

domain_file() { # FOLDER -> path of its domain file, or nothing
  local candidate
  for candidate in "$benchmarks/$1"/domain.pddl "$benchmarks/$1"/domain.hddl; do
    [[ -f "$candidate" ]] && {
      echo "$candidate"
      return
    }
  done
}

# The issue-3 suite: the small and middle problems of each domain, so that a
# run at the default limit ends in well under an hour on one core.
default_suite() {
  local n k file
  for n in {01..10}; do echo "pddl/gripper prob$n"; done
  for n in 4 5 6 7 8; do for k in 0 1 2; do echo "pddl/blocks probBLOCKS-$n-$k"; done; done
  # The logistics00 numbering has gaps (6-9 but no 6-3): take what exists.
  for file in "$benchmarks"/pddl/logistics00/probLOGISTICS-[456]-*.pddl; do
    [[ -f "$file" ]] && basename "$file" .pddl
  done | sort -V | sed 's|^|pddl/logistics00 |'
  for n in {01..05}; do echo "pddl/rovers p$n"; done
  for n in {01..05}; do echo "hddl/transport-po pfile$n"; done
  for n in {01..05}; do echo "hddl/blocksworld-to p$n"; done
  for n in {01..05}; do echo "hddl/transport-to pfile$n"; done
  for n in {01..03}; do echo "hddl/rover-po pfile$n"; done
}

# Every problem file beside a domain file, two levels down (LANGUAGE/DOMAIN).
all_suite() {
  local folder file
  for folder in "$benchmarks"/*/*/; do
    folder="${folder%/}"
    folder="${folder#"$benchmarks"/}"
    [[ -n "$(domain_file "$folder")" ]] || continue
    for file in "$benchmarks/$folder"/*.pddl "$benchmarks/$folder"/*.hddl; do
      [[ -f "$file" ]] || continue
      file="$(basename "$file")"
      [[ "$file" == domain.* ]] && continue
      echo "$folder ${file%.*}"
    done | sort -V -k2
  done
}

names=() domains=() problems=()
while read -r folder stem; do
  name="$folder/$stem"
  if [[ -n "$only" ]] && ! [[ "$name" =~ $only ]]; then continue; fi
  domain="$(domain_file "$folder")"
  if [[ -z "$domain" ]]; then
    note "skipping $name: no domain.pddl or domain.hddl in $benchmarks/$folder"
    continue
  fi
  problem="$benchmarks/$folder/$stem.${domain##*.}"
  if [[ ! -f "$problem" ]]; then
    note "skipping $name: $problem does not exist"
    continue
  fi
  names+=("$name") domains+=("$domain") problems+=("$problem")
done < <(if ((run_all)); then all_suite; else default_suite; fi)

total=${#names[@]}
((total > 0)) || die "no problem selected${only:+ (--only '$only' matched nothing)}"

if ((list_only)); then
  printf '%s\n' "${names[@]}"
  exit 0
fi

[[ -x "$ipem" ]] || die "no ipem binary at '$ipem'; build it (cmake --build build/release" \
  "--target ipem ipem_plugin_reduce ipem_plugin_linearize ipem_plugin_expand" \
  "ipem_plugin_ipem_strategy ipem_plugin_best_first) or pass --ipem PATH"
ipem="$(cd "$(dirname "$ipem")" && pwd)/$(basename "$ipem")"

cores="$(nproc 2>/dev/null || echo '?')"
((jobs > 1)) && [[ "$cores" =~ ^[0-9]+$ ]] && ((jobs > cores)) &&
  note "warning: --jobs $jobs exceeds the $cores cores: times will be inflated"

guard="$(awk -v t="$time_limit" -v m="$GUARD_MARGIN" 'BEGIN { print t + m }')"
work="$(mktemp -d "${TMPDIR:-/tmp}/ipem-planning-bench.XXXXXX")" ||
  die "cannot create a work directory"
note "work directory (kept): $work"

# ---------------------------------------------------------------------------
# One run. Writes DIR/result: one tab-separated line with the table's fields.

stat_value() { # KEY FILE -> the value of the first "KEY: value" line
  awk -v key="$1" 'index($0, key ": ") == 1 { print substr($0, length(key) + 3); exit }' "$2"
}

now() { date +%s.%N; }

# Names an exit status the way the table shows it when the run did not end
# on its own: the guard's kill, a signal, or an unexpected code.
describe_abnormal_exit() { # RC
  local rc="$1"
  if ((rc == 124 || rc == 137)); then
    echo "hung (killed after ${guard} s)"
  elif ((rc > 128)); then
    echo "crash (SIG$(kill -l "$((rc - 128))" 2>/dev/null || echo "$((rc - 128))"))"
  else
    echo "crash (exit $rc)"
  fi
}

# Runs "$ipem" ARGS... under the guard, in the background so that a TERM
# from the harness (Ctrl-C) reaches timeout and, through it, ipem. Returns
# ipem's exit status, or timeout's (124, 137) when the guard fired.
guarded_child=""
run_guarded() { # STDOUT STDERR ARGS... (STDERR may equal STDOUT)
  local stdout="$1" stderr="$2"
  shift 2
  if [[ "$stderr" == "$stdout" ]]; then
    timeout -k 5 "$guard" "$ipem" "$@" </dev/null >"$stdout" 2>&1 &
  else
    timeout -k 5 "$guard" "$ipem" "$@" </dev/null >"$stdout" 2>"$stderr" &
  fi
  guarded_child=$!
  wait "$guarded_child"
}

run_one() { # INDEX
  local i="$1" name="${names[$1]}" domain="${domains[$1]}" problem="${problems[$1]}"
  local dir
  dir="$work/$(printf '%03d' "$((i + 1))")-${name//\//_}"
  mkdir -p "$dir"

  # A problem naming another domain (IPC 2020's HDDL problems often do) is
  # read with a warning, as the competition tools read it.
  local args=(plan "$domain" "$problem" -o "$dir/plan" --time-limit "$time_limit")
  local validate_args=(validate "$domain" "$problem" "$dir/plan")
  [[ -n "$strategy" ]] && args+=(--strategy "$strategy")
  [[ -n "$threads" ]] && args+=(--threads "$threads")
  args+=("${plan_args[@]}")
  printf '%q ' "$ipem" "${args[@]}" >"$dir/command"
  echo >>"$dir/command"

  # Stopped by the harness: pass the TERM on and wait, so that no planner
  # outlives the harness.
  trap 'if [[ -n "$guarded_child" ]]; then
          kill -TERM "$guarded_child" 2>/dev/null
          wait "$guarded_child"
        fi
        exit 143' TERM
  local rc start end
  start="$(now)"
  run_guarded "$dir/stdout" "$dir/stderr" "${args[@]}"
  rc=$?
  end="$(now)"
  echo "$rc" >"$dir/exit_code"

  local status_line status solved=no valid=- external="" state
  status_line="$(stat_value status "$dir/stderr")"
  status="${status_line%% (*}"
  if ((rc == 0)) && [[ "$status" == solved ]]; then
    solved=yes
    state=""
    local vrc
    run_guarded "$dir/validate.out" "$dir/validate.out" "${validate_args[@]}"
    vrc=$?
    case "$vrc" in
      0) valid=yes ;;
      1) valid=no ;;
      2) valid="error (exit 2)" ;;
      *) valid="$(describe_abnormal_exit "$vrc")" ;;
    esac
    external="$(external_verdict "$domain" "$problem" "$dir/plan" "$dir/external.out")"
  elif ((rc == 0)); then
    state="exit 0 but status '${status_line:-missing}'"
  elif ((rc == 1)) && [[ -n "$status" ]]; then
    state="$status"
  elif ((rc == 1 || rc == 2)); then
    state="error (exit $rc)"
  else
    state="$(describe_abnormal_exit "$rc")"
  fi

  local time_s length expanded memory wall
  time_s="$(stat_value time "$dir/stderr")"
  length="$(stat_value 'plan length' "$dir/stderr")"
  expanded="$(stat_value 'plans expanded' "$dir/stderr")"
  memory="$(stat_value 'peak memory' "$dir/stderr")"
  wall="$(awk -v s="$start" -v e="$end" 'BEGIN { printf "%.3f", e - s }')"
  # A '|' would split a Markdown cell.
  state="${state//|//}"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$solved" "${state:--}" \
    "$valid" "${time_s% s}" "$wall" "${length:--}" "${expanded:--}" "${memory% MiB}" \
    "$(stat_value strategy "$dir/stderr")" "$external" >"$dir/result"

  echo "[$((i + 1))/$total] $name: ${state:-solved, valid: $valid${external:+, external: $external}}" \
    "(${wall} s wall)" >&2
}

# ---------------------------------------------------------------------------
# The competitions' own validators, each for its language, when on the PATH:
# VAL's `Validate DOMAIN PROBLEM PLAN` for PDDL (prints "Plan valid"), the
# IPC 2020 HTN verifier `pandaPIparser --verify DOMAIN PROBLEM PLAN` for
# HDDL (prints "Plan verification result: true", coloured). Their exit codes
# do not tell an invalid plan from a valid one in every version, so their
# words do.

external_validator() { # PROBLEM -> the program's name, or nothing
  local program=Validate
  [[ "$1" == *.hddl ]] && program=pandaPIparser
  command -v "$program" >/dev/null 2>&1 && echo "$program"
}

external_verdict() { # DOMAIN PROBLEM PLAN OUT -> yes | no | error (...) | nothing
  local program rc
  program="$(external_validator "$2")"
  [[ -n "$program" ]] || return 0
  local command=("$program" "$1" "$2" "$3")
  [[ "$program" == pandaPIparser ]] && command=("$program" --verify "$1" "$2" "$3")
  timeout -k 5 "$guard" "${command[@]}" </dev/null >"$4" 2>&1
  rc=$?
  if ((rc == 124 || rc == 137)); then
    echo "hung (killed after ${guard} s)"
  elif sed 's/\x1b\[[0-9;]*m//g' "$4" | grep -Eq '^Plan valid|Plan verification result: true'; then
    echo yes
  elif sed 's/\x1b\[[0-9;]*m//g' "$4" |
    grep -Eqi 'Plan (invalid|failed|verification result: false)|Goal not satisfied'; then
    echo no
  else
    echo "error (exit $rc)"
  fi
}

stop_all() {
  trap - INT TERM
  note "interrupted; stopping the running problems"
  local running_pids
  mapfile -t running_pids < <(jobs -pr)
  ((${#running_pids[@]} > 0)) && kill -TERM "${running_pids[@]}" 2>/dev/null
  wait
  note "runs so far kept in $work"
  exit 130
}
trap stop_all INT TERM

note "running $total problem(s), time limit ${time_limit} s, $jobs at once"
running=0
for ((i = 0; i < total; i++)); do
  if ((running >= jobs)); then
    wait -n
    ((running--))
  fi
  run_one "$i" &
  ((running++))
done
wait
trap - INT TERM

# ---------------------------------------------------------------------------
# The report.

results="$work/results.tsv"
printf 'problem\tsolved\tstatus\tvalid\ttime_s\twall_s\tplan_length\tplans_expanded\tpeak_memory_mib\tstrategy\texternal\n' \
  >"$results"
for ((i = 0; i < total; i++)); do
  result="$work/$(printf '%03d' "$((i + 1))")-${names[$i]//\//_}/result"
  if [[ -f "$result" ]]; then
    cat "$result"
  else
    printf '%s\tno\tharness error (no result)\t-\t\t\t-\t-\t\t\t\n' "${names[$i]}"
  fi
done >>"$results"

strategy_shown="$strategy"
if [[ -z "$strategy_shown" ]]; then
  strategy_shown="$(awk -F'\t' 'NR > 1 && $10 != "" { print $10; exit }' "$results")"
  strategy_shown="${strategy_shown:-unknown} (the planner's default)"
fi
suite_shown="issue-3 suite"
((run_all)) && suite_shown="all problems"

external_validators_shown() {
  local shown=() program
  for program in Validate pandaPIparser; do
    command -v "$program" >/dev/null 2>&1 && shown+=("$program ($(command -v "$program"))")
  done
  if ((${#shown[@]} == 0)); then
    echo "none on the PATH (the external column is empty)"
  else
    printf '%s\n' "${shown[@]}" | paste -sd ',' | sed 's/,/, /g'
  fi
}

report() {
  echo "## Planning benchmark, $(date '+%Y-%m-%d %H:%M')"
  echo
  echo "- ipem: \`$ipem\` ($("$ipem" --version 2>/dev/null | head -n 1))"
  echo "- problems: $suite_shown${only:+, --only '$only'}, from \`$benchmarks\`"
  local extra=""
  ((${#plan_args[@]} > 0)) && extra="; extra arguments: ${plan_args[*]}"
  echo "- strategy: $strategy_shown; time limit ${time_limit} s (guard ${guard} s);" \
    "threads: ${threads:-default}; ${jobs} at once on ${cores} cores$extra"
  echo "- external validators: $(external_validators_shown)"
  echo "- runs kept in \`$work\`"
  echo
  echo "| problem | solved | status | valid | external | time (s) | wall (s) | plan length | plans expanded | peak memory (MiB) |"
  echo "|---|---|---|---|---|--:|--:|--:|--:|--:|"
  awk -F'\t' 'NR > 1 {
    printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $11,
      ($5 == "" ? "-" : $5), ($6 == "" ? "-" : $6), $7, $8, ($9 == "" ? "-" : $9)
  }' "$results"
  echo
  awk -F'\t' 'NR > 1 {
    n++
    if ($2 == "yes") { solved++; solved_time += $5 }
    if ($4 == "yes") valid++
    if ($11 != "") { checked++; if ($11 == "yes") external++ }
  } END {
    printf "**Summary:** solved %d/%d, valid %d/%d", solved, n, valid, n
    if (solved > valid) printf " (%d solved plan(s) failed validation)", solved - valid
    if (checked > 0) printf ", externally valid %d/%d checked", external, checked
    printf "; planner time over solved problems %.3f s.\n", solved_time
  }' "$results"
}

if [[ -n "$out" ]]; then
  report | tee "$out"
else
  report
fi
note "runs kept in $work (results.tsv holds the table as tab-separated values)"
