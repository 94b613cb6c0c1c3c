#!/usr/bin/env bash
# Set up everything sphinxpy needs on a Debian machine, then install it into a
# virtual environment: gfortran, Open MPI, gcc and Python's venv and headers from apt
# when missing, the venv, the build tools and the package (editable: editing a .f90
# rebuilds on import).
# Usage: tools/setup.sh [VENV]   (default .venv)
set -euo pipefail
venv=${1:-.venv}
cd "$(dirname "$0")/.."

missing=()
command -v gfortran >/dev/null 2>&1 || missing+=(gfortran)
command -v mpirun >/dev/null 2>&1 || missing+=(openmpi-bin libopenmpi-dev)
command -v pkg-config >/dev/null 2>&1 || missing+=(pkg-config)
command -v cc >/dev/null 2>&1 || missing+=(gcc)
# A fresh Debian has python3 without venv/ensurepip and without the headers f2py builds against.
if command -v python3 >/dev/null 2>&1; then
  python3 -c "import ensurepip, venv" 2>/dev/null || missing+=(python3-venv)
  python3 -c "import os, sysconfig; assert os.path.isfile(os.path.join(
    sysconfig.get_paths()['include'], 'Python.h'))" 2>/dev/null || missing+=(python3-dev)
else
  missing+=(python3 python3-venv python3-dev)
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]} with apt-get"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; elif command -v sudo >/dev/null; then sudo=sudo; else
    echo "setup: need root (or sudo) to apt-get install ${missing[*]}" >&2; exit 1; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ ! -x "$venv/bin/python" ]; then
  echo "setup: creating the virtual environment $venv"
  python3 -m venv "$venv"
fi
py="$venv/bin/python"
# meson-python runs meson and ninja from PATH (also when it rebuilds on import).
export PATH="$(cd "$venv/bin" && pwd):$PATH"
"$py" -m pip install -q --upgrade pip
"$py" -m pip install -q meson-python meson ninja "numpy>=2.0"
echo "setup: building and installing sphinxpy (Fortran core, OpenMP)"
"$py" -m pip install -q --no-build-isolation -e ".[test]"
"$py" -c "import sphinxpy._core" && echo "setup: sphinxpy installed in $venv"
