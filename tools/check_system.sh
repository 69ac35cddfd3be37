#!/usr/bin/env bash
# Checks the system tools that `make setup` needs before it makes .venv, and names the Debian
# package for each missing one, one line each. Usage: tools/check_system.sh [PYTHON]
set -u
python=${1:-python3}
missing=0
need() {  # need MESSAGE-IF-MISSING COMMAND...
  local message=$1
  shift
  if ! "$@" >/dev/null 2>&1; then
    echo "dem_twin setup: $message" >&2
    missing=1
  fi
}
need "$python not found: apt-get install python3" command -v "$python"
if command -v "$python" >/dev/null 2>&1; then
  need "Python 3.11 to 3.13 needed (ROS 2 Jazzy wheels exist up to 3.13), $python is \
$("$python" -c 'import platform; print(platform.python_version())' 2>/dev/null)" \
    "$python" -c 'import sys; sys.exit(not (3, 11) <= sys.version_info[:2] <= (3, 13))'
  need "$python has no venv/ensurepip: apt-get install python3-venv" \
    "$python" -c 'import ensurepip, venv'
  need "$python has no C headers (Python.h) to build dem_msgs: apt-get install python3-dev" \
    "$python" -c 'import os, sys, sysconfig
sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))'
fi
need "cmake not found: apt-get install cmake" command -v cmake
need "g++ not found: apt-get install g++" command -v g++
exit $missing
