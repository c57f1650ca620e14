#!/usr/bin/env bash
# bfm-spectral vs pyFM's eigensolver (scipy eigsh shift-invert, sigma = -0.01) on TOSCA cat0
# and its midpoint subdivisions, same matrices, same run. Usage:
#   [REPEAT=R] bash bench/spectral_compare.sh [LEVELS (default "0 1 2 3")] [K (default 100)]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
levels="${1:-0 1 2 3}"
k="${2:-100}"
mesh="${BFM_CAT0:-$root/../shared/data/TOSCA_Isometric/vtx_5k/cat0.off}"
out="$here/out/spectral"
mkdir -p "$out"

. "$here/venv.sh"
bench_venv "import numpy, scipy, threadpoolctl" numpy scipy threadpoolctl
py="$venv/bin/python"

cd "$root"
# BFM_PROFILE=test (opt-level 2) reuses the test build when a release build is too costly.
profile="${BFM_PROFILE:-release}"
cargo build --profile "$profile" --quiet --example spectral_export
cargo build --profile "$profile" --quiet -p bfm-spectral --example spectral_solve
if [ "$profile" = release ]; then sub=release; else sub=debug; fi
bin="${CARGO_TARGET_DIR:-$root/target}/$sub/examples"

# The machine may set OPENBLAS_CORETYPE/OPENBLAS_L2_SIZE for old OpenBLAS builds; they slow
# the wheel's current OpenBLAS, so they are unset for the scipy runs only.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$py" -c \
  'import numpy, scipy, threadpoolctl; print("numpy", numpy.__version__, "scipy", scipy.__version__, [(i["internal_api"], i.get("architecture"), i["num_threads"]) for i in threadpoolctl.threadpool_info()])'

# REPEAT=R runs both solvers R times, alternating, and reports each one's median run (by
# seconds): on a shared machine single runs of the small levels vary by ±40 %.
repeat="${REPEAT:-1}"
printf '%8s %10s %10s %7s %11s %11s %10s %10s %6s\n' n bfm_s scipy_s ratio bfm_res scipy_res bfm_MiB scipy_MiB load
for level in $levels; do
  dir="$out/level$level"
  "$bin/spectral_export" "$mesh" "$level" "$dir" > "$dir.export.json"
  : > "$dir.bfm.json"
  : > "$dir.scipy.json"
  for _ in $(seq "$repeat"); do
    "$bin/spectral_solve" "$dir" "$k" >> "$dir.bfm.json"
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS="${SCIPY_THREADS:-1}" "$py" "$here/spectral_compare.py" "$dir" "$k" >> "$dir.scipy.json"
  done
  "$py" - "$dir.bfm.json" "$dir.scipy.json" "$(cut -d' ' -f1 /proc/loadavg)" <<'PY'
import json, sys
def median_run(path):
    runs = sorted((json.loads(l) for l in open(path) if l.strip()), key=lambda r: r["seconds"])
    return runs[len(runs) // 2]
b, s = (median_run(p) for p in sys.argv[1:3])
print(f"{b['n']:8d} {b['seconds']:10.3f} {s['seconds']:10.3f} {s['seconds']/b['seconds']:6.2f}x "
      f"{b['residual']:11.2e} {s['residual']:11.2e} {b['peak_rss_mib']:10.1f} {s['peak_rss_mib']:10.1f} "
      f"{sys.argv[3]:>6}")
PY
done
