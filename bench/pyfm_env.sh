# Shared set-up of the pyFM benchmarks (sourced by pyfm_compare.sh and zoomout_compare.sh):
# the venv with pyfmaps, the `py` runner with PYFM_THREADS BLAS/OpenMP threads (default 1),
# and the geodesic cache folder of "$dataset". Expects $here and $dataset.
. "$here/venv.sh"
cache="$(geodesic_cache "$dataset")"
threads="${PYFM_THREADS:-1}"
bench_venv "import pyFM" pyfmaps
py() {
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS="$threads" \
    OMP_NUM_THREADS="$threads" "$venv/bin/python" "$@"
}
