#!/usr/bin/env bash
# MatrixTree quick start on a fresh Debian 12 machine: installs what is missing (apt-get, as root
# or through sudo), configures and builds in Release, then runs one of:
#
#   ./quickstart.sh run    the main job on the embedded default scene
#   ./quickstart.sh test   the whole test suite (ctest; its summary is the last thing printed)
#
# BUILD_DIR (default: build) and JOBS (default: all cores) may be set in the environment.
set -euo pipefail
cd "$(dirname "$0")"

mode="${1:-}"
if [ "$mode" != run ] && [ "$mode" != test ]; then
  echo "usage: $0 run|test" >&2
  exit 2
fi
build_dir="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

packages=(
  cmake g++ make pkg-config
  libvtk9-dev python3-vtk9 python3-numpy libeigen3-dev
  pocl-opencl-icd ocl-icd-opencl-dev opencl-clhpp-headers clinfo
  libtet1.5-dev libgmp-dev libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri libembree-dev
)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

echo "== configuring ($build_dir, Release)"
# /usr/bin/python3 is the Python that Debian's VTK wraps for; another python3 may come first on
# PATH.
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
  >"$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
echo "== building with $jobs jobs (log: $build_dir/build.log)"
cmake --build "$build_dir" -j "$jobs" >"$build_dir/build.log" 2>&1 ||
  { grep -E "error|Error" -A5 "$build_dir/build.log" | head -100; exit 1; }

if [ "$mode" = run ]; then
  echo "== main job: matrixtree demo (pictures through Xvfb)"
  exec xvfb-run -a -s "-screen 0 1280x1024x24" "$build_dir/bin/matrixtree" demo
else
  echo "== tests"
  exec ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
fi
