#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A longer soak of the mesher than CI runs: random unions and stress cases from fresh seeds
# until the time is up, every mesh checked as in the corpus test.
#
#   bash scripts/soak.sh [MINUTES] [FIRST_SEED] [SIZES]     (default 60, 1000, 20000,50000)
#
# Needs a build (scripts/build.sh). Prints each failure and, at the end, the counts; exits 1
# when anything failed. Reproduce a failure with the seed it prints:
#   build/tests/ballmesh_corpus --suite random --seeds S --random-sizes N
#   build/tests/ballmesh_stress --seed S --cases 1 --dump
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
minutes=${1:-60} seed=${2:-1000} sizes=${3:-20000,50000}
corpus=$here/build/tests/ballmesh_corpus stress=$here/build/tests/ballmesh_stress
[ -x "$corpus" ] && [ -x "$stress" ] || { echo "soak: build first (bash scripts/build.sh)" >&2; exit 2; }
log=$(mktemp -d)
trap 'rm -rf "$log"' EXIT
end=$(( $(date +%s) + 60 * minutes ))
rounds=0 failed=0
while [ "$(date +%s)" -lt "$end" ]; do
  # One random union of each size and radius law, then 2,000 stress cases, from this seed.
  if ! "$corpus" --suite random --seeds "$seed" --random-sizes "$sizes" > "$log/corpus" 2>&1; then
    grep -E '^FAIL' "$log/corpus" || true
    failed=$((failed + 1))
  fi
  grep -E '^corpus:' "$log/corpus" | sed "s/^/seed $seed /"
  if ! "$stress" --seed $((seed * 2000)) --cases 2000 > "$log/stress" 2>&1; then
    grep -E '^FAIL' "$log/stress" || true
    failed=$((failed + 1))
  fi
  grep -E '^stress:' "$log/stress" | sed "s/^/seeds $((seed * 2000))+2000 /"
  seed=$((seed + 1)) rounds=$((rounds + 1))
done
echo "soak: $rounds rounds, $failed with failures"
[ "$failed" -eq 0 ]
