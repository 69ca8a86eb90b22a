#!/usr/bin/env bash
# ctest ssl_gateway_bus_smoke: both modes of navbench-ssl-gateway end to end, on a private
# network namespace (loopback only, multicast routed to lo), against navbench-ssl-probe:
# vision, robot control, simulator control and the game controller in both directions, the
# answers, hostile input on every port (each kind counted in the gateway's summary), and
# that the gateway keeps going. Needs root for `unshare -n`; skips (77) where it cannot.
#   usage: bus_smoke.sh GATEWAY PROBE
set -euo pipefail
gateway="$1"
probe="$2"

if [ "${NAVBENCH_SSL_NAMESPACE:-}" != "1" ]; then
  if ! unshare -n true 2>/dev/null; then
    echo "skip: no private network namespace here (unshare -n needs root)"
    exit 77
  fi
  exec unshare -n env NAVBENCH_SSL_NAMESPACE=1 "$0" "$@"
fi

ip link set lo up
ip link set lo multicast on
ip route replace 224.0.0.0/4 dev lo

tmp="$(mktemp -d)"
gw=""
cleanup() {
  if [ -n "$gw" ]; then kill -TERM "$gw" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

expect_counted() {  # summary kind...
  local summary="$1" kind
  shift
  for kind in "$@"; do
    if ! grep -q "\"$kind\"" "$summary"; then
      echo "FAIL: $kind is not counted in $summary:"
      cat "$summary"
      exit 1
    fi
  done
}

stop_gateway() {
  kill -TERM "$gw"
  wait "$gw"
  gw=""
}

echo "== --serve"
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
"$gateway" --serve --summary-json "$tmp/serve.json" &
gw=$!
"$probe" --serve --check --frames 120
stop_gateway
expect_counted "$tmp/serve.json" robot_control:undecodable robot_control:wrong_type \
  robot_control:unknown_robot robot_control:not_finite robot_control:too_fast \
  simulator_command:outside_field simulator_command:undecodable

echo "== --client"
"$gateway" --client --summary-json "$tmp/client.json" &
gw=$!
"$probe" --client --check --frames 120
stop_gateway
expect_counted "$tmp/client.json" vision:undecodable vision:not_finite simulator:probe_says_hi
echo "bus smoke: both modes pass"
