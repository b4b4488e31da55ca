#!/usr/bin/env bash
# The main job, given the lrnav binary. Until the simulator lands (issue #4) it replays the
# shared render set.
set -euo pipefail
lrnav=$1
shared=${LRNAV_SHARED_DIR:-$(cd "$(dirname "$0")/../.." && pwd)/shared}
exec "$lrnav" replay "$shared/datasets/corridor-renders/drive_00c"
