#!/usr/bin/env bash
# Runs one benchmark command and writes its dated record into docs/benchmarks/: the machine,
# the commit, the command and its raw output, as the book's benchmark pages quote them.
#
#   bash scripts/bench-record.sh TOPIC COMMAND...
#   bash scripts/bench-record.sh planners cargo bench --bench planners
#
# The record is docs/benchmarks/YYYY-MM-DD-TOPIC.md (today's UTC date); an existing record
# of the same day and topic is replaced. The command's exit status is the script's.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$#" -ge 2 ] || { echo "usage: $0 TOPIC COMMAND..." >&2; exit 2; }
topic="$1"
shift
record="docs/benchmarks/$(date -u +%F)-$topic.md"
output="$(mktemp)"
trap 'rm -f "$output"' EXIT
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
started="$(date -u '+%F %T UTC')"
set +e
"$@" >"$output" 2>&1
status=$?
set -e
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"
commit="$(git rev-parse --short HEAD)"
dirty=""
git diff --quiet HEAD -- . ':!docs' || dirty=" (with uncommitted changes outside docs/)"
{
  echo "# Benchmark record: $topic"
  echo
  echo "- **Date**: $started"
  echo "- **Commit**: \`$commit\`$dirty"
  echo "- **Command**: \`$*\`"
  echo "- **Exit status**: $status"
  echo "- **Machine**: $(nproc) CPUs, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)," \
    "$(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo), $(uname -sr)," \
    "$(rustc --version); $(grep -q hypervisor /proc/cpuinfo && echo 'a virtual machine (the CPU reports a hypervisor)' || echo 'no hypervisor reported')"
  echo "- **Load average** (1, 5, 15 min) before: $load_before; after: $load_after"
  echo
  echo "## Raw output"
  echo
  echo '```text'
  # Cargo's own progress lines are not the benchmark's output.
  grep -v -E '^\s*(Compiling|Finished|Running|Downloaded|Downloading|Blocking|Updating|Locking|Adding) ' "$output" || true
  echo '```'
} >"$record"
echo "wrote $record (exit status $status)"
exit "$status"
