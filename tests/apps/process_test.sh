# Sourced by the tests that run programs as processes: a work directory, removed at exit
# together with every process whose pid is added to `pids`, and `fail`, which prints the tail
# of each log named in `logs` ($work/<name>.log) and exits 1.
work=$(mktemp -d)
pids=()
logs=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  local f
  for f in "${logs[@]}"; do
    [ -f "$work/$f.log" ] && { echo "--- $f.log" >&2; tail -n 40 "$work/$f.log" >&2; }
  done
  exit 1
}
