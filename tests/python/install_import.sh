#!/usr/bin/env bash
# Installs the build into a temporary prefix and imports apfc from the prefix's Python folder,
# away from the build and source trees.
# usage: install_import.sh BUILD_DIR PYTHON PYTHON_INSTALL_DIR VERSION
set -euo pipefail
build=$1 python=$2 pydir=$3 version=$4
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/$pydir/apfc/__init__.py"
test -f "$prefix/$pydir/apfc/__init__.pyi"
test -f "$prefix/$pydir/apfc/py.typed"
cd "$prefix"
got=$(env -u PYTHONPATH PYTHONPATH="$prefix/$pydir" "$python" -c \
  "import apfc, os; assert os.path.dirname(apfc.__file__).startswith('$prefix'), apfc.__file__; print(apfc.__version__)")
if [ "$got" != "$version" ]; then
  echo "install_import: expected version $version, got '$got'" >&2
  exit 1
fi
echo "apfc $got imported from $prefix/$pydir"
