#!/usr/bin/env bash
# The bash completion offers what the program's --help lists: subcommands, a subcommand's
# options, the choices of an option's value, and files for FILE arguments.
#   completion_test.sh <trajex.bash> <trajex executable>
set -euo pipefail
completion=$1
trajex=$2

# shellcheck source=/dev/null
source "$completion"
if [[ $(complete -p trajex) != *"-F _trajex"* ]]; then
  echo "FAIL: $completion does not register a completion for trajex" >&2
  exit 1
fi

failures=0
# complete WORD... : the words typed so far, the last one being completed.
complete_words() {
  COMP_WORDS=("$trajex" "$@")
  COMP_CWORD=$#
  COMP_LINE="${COMP_WORDS[*]}"
  COMP_POINT=${#COMP_LINE}
  COMPREPLY=()
  _trajex
}
expect() {
  local want=$1
  shift
  complete_words "$@"
  local offered
  for offered in "${COMPREPLY[@]}"; do
    [[ $offered == "$want" ]] && return 0
  done
  echo "FAIL: trajex $* <TAB> does not offer $want (offered: ${COMPREPLY[*]})" >&2
  failures=$((failures + 1))
}
expect_not() {
  local unwanted=$1
  shift
  complete_words "$@"
  local offered
  for offered in "${COMPREPLY[@]}"; do
    if [[ $offered == "$unwanted" ]]; then
      echo "FAIL: trajex $* <TAB> offers $unwanted" >&2
      failures=$((failures + 1))
    fi
  done
}

expect exaggerate ""
expect exaggerate "ex"
expect segment-eval "segment"
expect_not info "ex"
expect --version "--"
expect --keep-feet exaggerate "--"
expect --keep-feet exaggerate --stretch 1.5 "--ke"
expect --output exaggerate walk.bvh "--out"
expect -o exaggerate "-"
expect_not --keep-feet info "--"
expect cartoon exaggerate --mode ""
expect segment batch --op "se"
# Files for the take and for TEXT values (here: the output).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
touch "$tmp/walk.bvh"
expect "$tmp/walk.bvh" exaggerate "$tmp/wa"
expect "$tmp/walk.bvh" exaggerate -o "$tmp/w"
# After a flag comes a new word, not the flag's value.
expect --joint-limits exaggerate --keep-feet "--joint-"

if [[ $failures -gt 0 ]]; then
  echo "$failures completion check(s) failed" >&2
  exit 1
fi
echo "bash completion: all checks passed"
