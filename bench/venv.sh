# Shared by the bench scripts (sourced). `bench_venv IMPORTS PACKAGE...` creates bench/.venv
# when it is missing and pip-installs the PACKAGEs when the Python statement IMPORTS fails
# in it; sets $venv to the venv's folder.
bench_venv() {
  local imports=$1
  shift
  venv="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/.venv"
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  "$venv/bin/python" -c "$imports" 2>/dev/null || "$venv/bin/pip" install --quiet "$@"
}
