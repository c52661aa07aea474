#!/usr/bin/env bash
# etde-pig.sh: start this board's etde components with the boards profile; stop them all on
# SIGINT/SIGTERM or when one exits.   etde-pig.sh BIN_DIR COMPONENT... [-- CAMERA_ARGS...]
#   e.g. on the camera board:  etde-pig.sh /opt/etde/bin camera pose -- --recording /data/run1
#        on the EDE/TDE board: etde-pig.sh /opt/etde/bin elbow tee
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BIN="${1:?usage: etde-pig.sh BIN_DIR COMPONENT... [-- CAMERA_ARGS...]}"
shift
COMPONENTS=()
while (($#)) && [[ "$1" != "--" ]]; do COMPONENTS+=("$1"); shift; done
[[ "${1:-}" == "--" ]] && shift
CAMERA_ARGS=("$@")
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$HERE/cyclonedds-boards.xml}"
export ETDE_DOMAIN="${ETDE_DOMAIN:-7}"
if (($(cat /proc/sys/net/core/rmem_max) < 33554432)); then
  sysctl -q -w net.core.rmem_max=67108864 || {
    echo "etde-pig: net.core.rmem_max < 32 MiB and not raisable: run as root" >&2; exit 2; }
fi
# SCHED_FIFO priority for every component (ETDE_RT_PRIO, default 20; 0 = ordinary scheduling):
# see deploy/README.md, "Latency on a busy machine".
RT_PRIO="${ETDE_RT_PRIO:-20}"
RT=()
[[ "$RT_PRIO" != 0 ]] && RT=(chrt -f "$RT_PRIO")
set -m
PIDS=()
trap 'for p in "${PIDS[@]}"; do kill -TERM -- -"$p" 2>/dev/null || true; done; wait' EXIT
trap 'exit 0' INT TERM
for c in "${COMPONENTS[@]}"; do
  args=()
  [[ "$c" == camera ]] && args=("${CAMERA_ARGS[@]}")
  "${RT[@]}" "$BIN/etde-$c" "${args[@]}" &
  PIDS+=($!)
done
wait -n  # the first one to exit ends the board's run
