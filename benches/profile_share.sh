#!/usr/bin/env bash
# The kernel share of the landing string's Newton iteration by the profiler:
# for each binary of `benches/drivers/landing_string_iterations.rs` given (built from
# different commits, say), in turn for ROUNDS rounds, `perf record` of 800
# iterations, then the share of samples outside the banded elimination
# (symbols of `newton::banded` and the copies it makes, memmove/memcpy).
# Not run by CI; needs `perf`. See benches/README.md.
#
#   benches/profile_share.sh ROUNDS BINARY...
set -euo pipefail
if [ "$#" -lt 2 ]; then
    echo "usage: $0 ROUNDS BINARY..." >&2
    exit 1
fi
rounds=$1
shift
data=$(mktemp)
trap 'rm -f "$data"' EXIT
for round in $(seq 1 "$rounds"); do
    for bin in "$@"; do
        perf record -q -o "$data" "$bin" 800 >/dev/null 2>&1
        perf report -i "$data" --no-children --stdio --sort symbol 2>/dev/null |
            awk -v bin="$bin" -v round="$round" '
                /^ +[0-9.]+%/ {
                    p = $1; sub("%", "", p); total += p
                    if ($0 ~ /banded|memmove|memcpy/) lu += p
                }
                END { printf "round %d  %s  kernel side %.2f %%\n", round, bin, total - lu }'
    done
done
