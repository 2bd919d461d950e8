#!/usr/bin/env bash
# Usage: check_no_simulator.sh BINARY. Fails if the explorer-only program holds any of the
# simulator (camnet_sim: the Simulator, its scenarios, the renderer, the fast observation path).
set -euo pipefail
bin=${1:?binary}
if nm -C "$bin" | grep -Eq 'camnet::(Simulator|Renderer|RunScenario|LoadScenario|FastObservationSource|PlanManoeuvre)'; then
  echo "the explorer-only program holds simulator code:"
  nm -C "$bin" | grep -E 'camnet::(Simulator|Renderer|RunScenario|LoadScenario|FastObservationSource|PlanManoeuvre)' | head
  exit 1
fi
"$bin"
echo "ok: the explorer links no simulator code"
