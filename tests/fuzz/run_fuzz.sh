#!/usr/bin/env bash
# Runs every fuzz target of a NBV_FUZZ=ON build tree for SECONDS each (`make fuzz`):
# first the committed corpus (tests/fuzz/corpus/<target>/) once, then fuzzing from a copy of
# it, so that new inputs and crash files stay in BUILD/fuzz-work/<target>/ and never in the
# tree. Prints executions, new inputs and crashes per target; exits 1 when any target
# crashed (a crash file to add to the corpus, tests/fuzz/README.md).
#   usage: tests/fuzz/run_fuzz.sh BUILD SECONDS [TARGET...]
set -uo pipefail
build=$1
seconds=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config models database calibration replay er1)
# Findings: any sanitizer report; leaks too. Limits: 2 GiB of memory, 10 s per input.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
limits=(-rss_limit_mb=2048 -timeout=10 -max_len=8192)
failed=0
summary=""
for t in "${targets[@]}"; do
  exe=$build/tests/fuzz/nbv_fuzz_$t
  work=$build/fuzz-work/$t
  rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
  cp "$here/corpus/$t/"* "$work/corpus/"
  seeds=$(ls "$work/corpus" | wc -l)
  dict=()
  [ -f "$here/$t.dict" ] && dict=(-dict="$here/$t.dict")
  echo "== fuzz $t: replaying $seeds corpus files, then ${seconds} s"
  "$exe" "${limits[@]}" -runs=0 -artifact_prefix="$work/artifacts/" "$here/corpus/$t" \
    > "$work/replay.log" 2>&1
  replay=$?
  "$exe" "${limits[@]}" "${dict[@]}" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "$work/corpus" > "$work/fuzz.log" 2>&1
  status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/fuzz.log" | tail -1)
  crashes=$(ls "$work/artifacts" | wc -l)
  found=$(( $(ls "$work/corpus" | wc -l) - seeds ))
  line=$(printf '%-12s %10s execs %7s exec/s %5d new inputs %3d crashes' \
         "$t" "${execs:-?}" "${rate:-?}" "$found" "$crashes")
  echo "fuzz: $line"
  summary+="$line"$'\n'
  if [ $replay -ne 0 ] || [ $status -ne 0 ] || [ "$crashes" -gt 0 ]; then
    failed=1
    echo "fuzz: $t FAILED (corpus replay exit $replay, fuzzing exit $status); log: $work/fuzz.log"
    grep -m1 -A12 -E '==[0-9]+==ERROR|finding:|runtime error|terminate called|Test unit written' \
      "$work/replay.log" "$work/fuzz.log" || true
    ls "$work/artifacts"
  fi
done
echo "fuzz: summary (${seconds} s per target)"
printf '%s' "$summary"
exit $failed
