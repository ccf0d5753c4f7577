#!/usr/bin/env bash
# pip installs the scenemark package from the source tree into a fresh virtual environment,
# without network (docs/python.md), reusing this build's compiled module; then imports it there.
#   pip_install_check.sh PYTHON SOURCE_DIR BUILD_DIR
set -euo pipefail
python=$1 source=$2 build=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv --system-site-packages "$work/venv"
SCENEMARK_CMAKE_BUILD_DIR="$build" PIP_NO_INDEX=1 "$work/venv/bin/pip" install --quiet --no-build-isolation \
  --no-deps "$source/python"
cd "$work"  # away from the source tree: the installed package must be the one imported
"$work/venv/bin/python" - <<'PY'
import scenemark, sys, pathlib
where = pathlib.Path(scenemark.__file__).resolve()
assert str(where).startswith(sys.prefix), where
assert (where.parent / "__init__.pyi").exists(), "type stubs installed"
print("scenemark", scenemark.__version__, "installed at", where.parent)
PY
