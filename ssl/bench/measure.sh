#!/usr/bin/env bash
# The gateway's added latency and CPU (docs/ssl_protocols.md, "Performance"), both modes,
# on a private network namespace: navbench-ssl-probe stands in for navbench-sim and a team
# AI (--serve) and for an external simulator and navbench's planners (--client).
#   usage: ssl/bench/measure.sh [BUILD_DIR] [FRAMES]     (as root, for unshare -n)
set -euo pipefail
build="${1:-build}"
frames="${2:-1800}"
if [ "${NAVBENCH_SSL_NAMESPACE:-}" != "1" ]; then
  exec unshare -n env NAVBENCH_SSL_NAMESPACE=1 "$0" "$@"
fi
ip link set lo up
ip link set lo multicast on
ip route replace 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
for mode in serve client; do
  echo "== --$mode, $frames frames at 60 Hz"
  "$build/bin/navbench-ssl-gateway" --"$mode" --summary-json "/tmp/ssl-measure-$mode.json" \
    2>/tmp/ssl-measure-$mode.log &
  gw=$!
  "$build/bin/navbench-ssl-probe" --"$mode" --frames "$frames" --json "/tmp/ssl-probe-$mode.json"
  kill -TERM "$gw"
  wait "$gw"
  grep "done;" "/tmp/ssl-measure-$mode.log" | sed 's/^navbench-ssl-gateway: /gateway itself: /'
done
