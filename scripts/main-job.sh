#!/usr/bin/env bash
# The main job, given the lrnav binary: the whole controller in closed loop in the simulator
# on the built-in floor plan, default simulated minutes (issue #4). Progress on stderr, the
# summary on stdout.
set -euo pipefail
lrnav=$1
exec "$lrnav" sim
