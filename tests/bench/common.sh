# Shared by the release benchmarks (source it): the project's lmp, MPI as
# root, and the helpers both use.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
. "$here/build/env.sh"
[ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# loop time per step of a log's last run of one step or more (a relaxed bed's
# summary ends the log with a run 0)
per_step() { awk '/^Loop time/ && $9 > 0 {t = $4 / $9} END {if (t != "") print t}' "$1"; }
# loop time per step of a release log's bed relaxation (empty without one): the
# same work in runs that differ after it, so a control of the machine's speed
relax_step() { awk '/^Loop time/ && $9 > 0 {t = $4 / $9} /^relaxed for/ {print t; exit}' "$1"; }
# a directory holding a copy of the bed in $bed, for one release
prep() { mkdir -p "$1" && cp "$bed"/bed.restart "$bed"/bed.params.in "$1"/; }
# a number to 3 significant digits from a Python expression
py() { "$HELESHAW_PYTHON" -c "print(f'{$1:.3g}')"; }
