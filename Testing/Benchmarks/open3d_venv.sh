#!/usr/bin/env bash
# Makes the venv BenchRays runs Open3D from (`BenchRays --open3d <venv>/bin/python`): the
# open3d-cpu wheel, in its own process. Needs PyPI, and libusb-1.0-0 (Debian), which the wheel
# loads. Tests and CI do not use it.
set -euo pipefail
venv="${1:-$HOME/.cache/matrixtree-open3d}"
python="${PYTHON:-python3}"
"$python" -m venv "$venv"
"$venv/bin/pip" install --quiet open3d-cpu numpy
"$venv/bin/python" -c "import open3d; print('Open3D', open3d.__version__, 'in $venv')"
