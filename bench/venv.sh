# Shared by the bench scripts (sourced): the virtual environment, the geodesic cache folder,
# the release CLI and the Python package. `bench_venv IMPORTS PACKAGE...` creates
# bench/.venv when it is missing and pip-installs the PACKAGEs when the Python statement
# IMPORTS fails in it; sets $venv to the venv's folder.
bench_venv() {
  local imports=$1
  shift
  venv="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/.venv"
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  "$venv/bin/python" -c "$imports" 2>/dev/null || "$venv/bin/pip" install --quiet "$@"
}

# `geodesic_cache DATASET_DIR`: prints the geodesic cache folder the benchmarks pass to
# `bfm eval --cache`: $BFM_GEODESIC_CACHE when set, else bfm's default for the dataset.
geodesic_cache() {
  echo "${BFM_GEODESIC_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/bfm/geodesics/$(basename "$1")}"
}

# `bench_cli`, from the project root: builds the release `bfm` and sets $bfm to its path.
bench_cli() {
  cargo build --release --quiet -p bfm --bin bfm
  bfm="${CARGO_TARGET_DIR:-$PWD/target}/release/bfm"
}

# `bench_package`, from the project root: installs the Python package from source into
# $venv (a release build), then `bench_cli`.
bench_package() {
  "$venv/bin/pip" install --quiet --disable-pip-version-check ./crates/bfm-py
  bench_cli
}
