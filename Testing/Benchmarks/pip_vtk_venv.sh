#!/usr/bin/env bash
# Makes the venv that `matrixtree-bench` runs VTK's wheel from (pip install vtk): the one-shot
# probe's peer in its own process. Needs a Python with venv and access to PyPI; tests and CI do
# not use it. The bench finds it at ~/.cache/matrixtree-pip-vtk (or MATRIXTREE_PIP_VTK_PYTHON).
set -euo pipefail
venv="${1:-$HOME/.cache/matrixtree-pip-vtk}"
python="${PYTHON:-python3}"
"$python" -m venv "$venv"
"$venv/bin/pip" install --quiet "vtk>=9.7" numpy
"$venv/bin/python" -c "import vtk; print('VTK', vtk.vtkVersion.GetVTKVersion(), 'in $venv')"
