#!/usr/bin/env bash
# MatrixTree quick start on a fresh Debian 12 machine: installs what is missing (apt-get, as root
# or through sudo), configures and builds in Release, then runs one of:
#
#   ./quickstart.sh run    the main job on the embedded default scene
#   ./quickstart.sh test   the whole test suite (ctest; its summary is the last thing printed)
#
# `test` first builds and runs the sanitizer suites (the section below; Testing/Sanitizers), each
# in its own build directory next to the main one (build-asan, build-tsan), then the Release suite
# last. A failing sanitizer suite makes the script exit nonzero, after the Release suite has run.
#
# BUILD_DIR (default: build) and JOBS (default: all cores) may be set in the environment;
# MATRIXTREE_SANITIZERS picks the sanitizer suites: unset or 1 (all three: asan, tsan and fuzz,
# the libFuzzer targets), a comma-separated list of them, or 0 (none, for a quick local run).
set -euo pipefail
cd "$(dirname "$0")"

mode="${1:-}"
if [ "$mode" != run ] && [ "$mode" != test ]; then
  echo "usage: $0 run|test" >&2
  exit 2
fi
build_dir="$(realpath -m "${BUILD_DIR:-build}")" # absolute: the suites build paths from it
jobs="${JOBS:-$(nproc)}"

packages=(
  cmake g++ make pkg-config
  libvtk9-dev python3-vtk9 python3-numpy libeigen3-dev
  pocl-opencl-icd ocl-icd-opencl-dev opencl-clhpp-headers clinfo
  libtet1.5-dev libgmp-dev libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri libembree-dev openmpi-bin libopenmpi-dev python3-mpi4py
  clang libclang-rt-14-dev
  paraview paraview-dev
)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

#------------------------------------------------------------------------------
# Sanitizer suites (test only; issue 11). GoogleTest executables only (target matrixtree_gtests,
# plus the Python modules for ASan), Debug with -O1 -g, MATRIXTREE_SANITIZE (CMakeLists.txt).
# Their own PoCL kernel cache, emptied before each run: a warm ~/.cache/pocl changes nothing.
#
# Test cases the sanitizers fail on because of known bugs in MatrixTree's own code. They are left
# out of the sanitized runs only (the Release suite runs them); each entry names its bug. Fix the
# bug, then delete its entry.
asan_known_bugs=(
  # One entry per bug: a comment naming it (sanitizer, function, file:line), then a ctest regex
  # of the test cases it fails, e.g.
  # 'SharedHeaders\.LevelArithmeticIsBitIdenticalOnHostAndDevice(InFloat|InDouble)$'
)
tsan_known_bugs=()
# LeakSanitizer's tracer used to crash at exit in some OpenCL tests ("DTLS 6 at
# 0x000000000ebd-...", then "Tracer caught signal 11"; no leak, no bug of ours). Up to GCC 13 and
# LLVM 16 the runtime's __tls_get_addr interceptor takes a dynamic TLS block whose start is 16 bytes
# into a page for a pre-2.25 glibc header and reads a bogus range from the two words before it;
# PoCL's dlopen'ed kernels land there by chance. intercept_tls_get_addr=0 turns that guess off (the
# static TLS and the threads' stacks are still scanned), so every test runs with leaks checked.
sanitizer_common_options=intercept_tls_get_addr=0
# AddressSanitizer unmaps, at a thread's exit, whatever alternate signal stack the thread has
# registered, taking it for its own (google/sanitizers#1152; compiler-rt fixed it in 2026, after
# GCC 12). PoCL's LLVM registers its own on the threads that compile kernels, and
# OpenCLRuntime.FirstUseOnEightThreads.100Processes then died at a thread's exit with "failed to
# deallocate ... unable to unmap" (three runs of three on 2026-12-21). use_sigaltstack=0: ASan
# sets up no stack of its own, so it unmaps none (it only loses its report of stack overflows).
asan_options="$sanitizer_common_options:use_sigaltstack=0"

sanitizers="${MATRIXTREE_SANITIZERS:-1}"
if [ "$mode" != test ] || [ "$sanitizers" = 0 ]; then
  sanitizers=""
elif [ "$sanitizers" = 1 ]; then
  sanitizers="asan,tsan,fuzz"
fi
sanitizers_dir="$PWD/Testing/Sanitizers"

join_regex() { local IFS='|'; echo "$*"; }

# sanitized_build <dir> <sanitizers> <python ON|OFF> <target>...: configure and build (logs in
# <dir>).
sanitized_build() {
  local dir="$1" flags="$2" python="$3"
  shift 3
  mkdir -p "$dir"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DMATRIXTREE_SANITIZE="$flags" \
    -DMATRIXTREE_BUILD_BENCHMARKS=OFF -DMATRIXTREE_WRAP_PYTHON="$python" \
    -DPython3_EXECUTABLE=/usr/bin/python3 >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; return 1; }
  # The build runs each test executable to discover its tests: the run's sanitizer options apply.
  "${no_aslr[@]}" cmake --build "$dir" -j "$jobs" --target "$@" >"$dir/build.log" 2>&1 ||
    { grep -E "error|Error" -A5 "$dir/build.log" | head -100; return 1; }
}

# sanitized_ctest <dir> <log name> <ctest argument>...: run, keep the whole log in <dir>, print the
# failing tests' output and the summary.
sanitized_ctest() {
  local dir="$1" log="$1/$2.log"
  shift 2
  local rc=0
  "${no_aslr[@]}" ctest --test-dir "$dir" --output-on-failure -j "$jobs" "$@" >"$log" 2>&1 || rc=$?
  # The summary starts at ctest's "N% tests passed" line.
  local summary
  summary=$(grep -n "tests passed" "$log" | tail -n 1 | cut -d: -f1)
  summary=${summary:-$(($(wc -l <"$log") + 1))}
  if [ $rc -ne 0 ]; then
    # The failing tests' output (sanitizer reports can run to thousands of lines: the first 400).
    head -n $((summary - 1)) "$log" |
      grep -vE "^ +Start +[0-9]+: |Test +#[0-9]+: .* Passed |^Test project" | head -n 400
    echo "   (the whole log: $log)"
    tail -n +"$summary" "$log"
  else
    sed -n "$summary,/^Total Test time/p" "$log"
  fi
  return $rc
}

# TSan's shadow memory needs a fixed address layout; some kernels' wide ASLR breaks it
# ("unexpected memory mapping"). Run without address randomization where the system allows it.
no_aslr=()
if setarch "$(uname -m)" -R true 2>/dev/null; then
  no_aslr=(setarch "$(uname -m)" -R)
fi

# A part of a suite failed: say so now, and again before the Release suite.
failures_file=$(mktemp)
failed() {
  echo "   FAILED: $1"
  echo "$1" >>"$failures_file"
}

# asan_suite <dir>, tsan_suite <dir>: each runs in a subshell, so what they export stays there.
asan_suite() {
  local dir="$1"
  mkdir -p "$dir"
  rm -rf "$dir/pocl-cache"
  export POCL_CACHE_DIR="$(cd "$dir" && pwd)/pocl-cache"
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  export LSAN_OPTIONS="suppressions=$sanitizers_dir/lsan.supp:print_suppressions=0"
  export ASAN_OPTIONS=detect_leaks=0:$asan_options
  unset LD_PRELOAD VTK_SMP_BACKEND_IN_USE
  sanitized_build "$dir" address,undefined ON matrixtree_gtests matrixtree_python_modules ||
    { failed "ASan+UBSan build ($dir/build.log)"; return; }
  local excluded=()
  [ ${#asan_known_bugs[@]} -eq 0 ] || excluded=(-E "$(join_regex "${asan_known_bugs[@]}")")
  echo "   left out, known bugs (quickstart.sh, asan_known_bugs): ${asan_known_bugs[*]:-none}"
  # Leaks are checked (suppressions: Testing/Sanitizers/lsan.supp) except in the rendering
  # tests: Mesa unloads its driver at exit, and what the driver still held then shows as leaks
  # allocated from an unknown module, which no suppression can name.
  echo "   C++ tests, leaks checked"
  ASAN_OPTIONS=detect_leaks=1:$asan_options sanitized_ctest "$dir" ctest-unit -L unit \
    "${excluded[@]}" || failed "ASan+UBSan C++ tests ($dir/ctest-unit.log)"
  echo "   rendering tests (Xvfb), leaks not checked"
  sanitized_ctest "$dir" ctest-rendering -L rendering "${excluded[@]}" ||
    failed "ASan+UBSan rendering tests ($dir/ctest-rendering.log)"
  # The C++ MPI tests under mpirun (the ranks are sanitized processes; Open MPI is not
  # instrumented and keeps its allocations to the end, so leaks are not checked).
  echo "   C++ MPI tests (mpirun), leaks not checked"
  sanitized_ctest "$dir" ctest-mpi -L mpi -R '^MPI\.PProbeFilter\.' "${excluded[@]}" ||
    failed "ASan+UBSan MPI tests ($dir/ctest-mpi.log)"
  # /usr/bin/python3 is not instrumented: the runtimes are preloaded, and leaks are not checked
  # (the interpreter keeps its objects to the end by design).
  local runtimes
  runtimes=$(ldd "$dir/lib/libvtkMatrixTreeCore.so" | awk '/lib(asan|ubsan)\.so/ { print $3 }' |
    tr '\n' ' ')
  echo "   Python tests, LD_PRELOAD=$runtimes"
  LD_PRELOAD="$runtimes" sanitized_ctest "$dir" ctest-python -R '^Python\.' "${excluded[@]}" ||
    failed "ASan+UBSan Python tests ($dir/ctest-python.log)"
}

tsan_suite() {
  local dir="$1"
  mkdir -p "$dir"
  rm -rf "$dir/pocl-cache"
  export POCL_CACHE_DIR="$(cd "$dir" && pwd)/pocl-cache"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
  TSAN_OPTIONS+=":suppressions=$sanitizers_dir/tsan.supp"
  # Never TBB, VTK's default SMP backend here: it is not instrumented, and TSan reports hundreds
  # of false races in its work stealing (Testing/Sanitizers/tsan.supp).
  export VTK_SMP_BACKEND_IN_USE=Sequential
  unset LD_PRELOAD
  sanitized_build "$dir" thread OFF matrixtree_gtests ||
    { failed "TSan build ($dir/build.log)"; return; }
  local excluded=()
  [ ${#tsan_known_bugs[@]} -eq 0 ] || excluded=(-E "$(join_regex "${tsan_known_bugs[@]}")")
  echo "   left out, known bugs (quickstart.sh, tsan_known_bugs): ${tsan_known_bugs[*]:-none}"
  # The tests that start threads themselves, with VTK's SMP serial.
  echo "   threaded tests (Thread, Concurrent or Parallel in the name), SMP backend Sequential"
  sanitized_ctest "$dir" ctest-threads -R 'Thread|Concurren|Parallel' "${excluded[@]}" ||
    failed "TSan threaded tests ($dir/ctest-threads.log)"
  # The host paths in parallel: vtkSMPTools on VTK's STDThread backend (std::threads, which TSan
  # sees start and join). Left out for time: the 16M-element primitives, and the primitives'
  # device variants (PoCL's threads run uninstrumented kernels there); for time too, the OpenCL
  # first-use test (it starts its own threads and ran above, 110 s here), and two tests whose
  # host paths others cover: the leaf-budget limit (one build that fails, 85 s) and any-hit rays
  # over 24 configurations (76 s; the far-camera and grazing-ray tests trace the same code).
  echo "   host paths, SMP backend STDThread (not the 16M or device primitives)"
  VTK_SMP_BACKEND_IN_USE=STDThread sanitized_ctest "$dir" ctest-smp -L 'unit|rendering' \
    -E "$(join_regex '16M' '/Device$' '^OpenCLPrimitivesDevice\.' 'FirstUseOnEightThreads' \
      'AnUnreachableLeafBudget' 'AnyHitsOccludeExactlyWhereFirstHitsDo' "${tsan_known_bugs[@]}")" ||
    failed "TSan host paths ($dir/ctest-smp.log)"
}

# fuzz_suite <dir>: the libFuzzer targets (Testing/Fuzz) built with clang, ASan and UBSan, each run
# for MATRIXTREE_FUZZ_SECONDS (default 60) from its seeds, with a fixed seed. A crash, a timeout
# (10 s per input) or 4 GB is a failure and leaves its input in <dir>/artifacts. (The crashes found
# so far are CLI tests of the Release suite: Testing/Fuzz/regressions.)
fuzz_suite() {
  local dir="$1" seconds="${MATRIXTREE_FUZZ_SECONDS:-60}"
  mkdir -p "$dir/artifacts"
  rm -rf "$dir/pocl-cache"
  export POCL_CACHE_DIR="$dir/pocl-cache"
  export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ \
    "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g" \
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
    "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" -DMATRIXTREE_FUZZ=ON \
    -DMATRIXTREE_WRAP_PYTHON=OFF -DMATRIXTREE_BUILD_BENCHMARKS=OFF \
    -DPython3_EXECUTABLE=/usr/bin/python3 >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; failed "fuzz configure ($dir/configure.log)"; return; }
  cmake --build "$dir" -j "$jobs" --target mtFuzzMesh mtFuzzReaders >"$dir/build.log" 2>&1 ||
    { grep -E "error" -A5 "$dir/build.log" | head -50; failed "fuzz build ($dir/build.log)"; return; }
  local fuzzer corpus options=(-seed=1 -timeout=10 -rss_limit_mb=4096 -detect_leaks=0
    "-artifact_prefix=$dir/artifacts/")
  # Every format the CLI reads. VTK's readers run in a child process (Apps/mtChildProcessRead.h),
  # where their crashes (VTK 9.1's legacy and OBJ readers, within seconds) are error messages;
  # their ASan reports in the log are the children's. The fork makes those formats ~30x slower.
  unset MT_FUZZ_FORMATS
  for fuzzer in mesh readers; do
    local binary="$dir/bin/mtFuzz${fuzzer^}"
    corpus="$dir/corpus-$fuzzer"
    rm -rf "$corpus" && mkdir -p "$corpus"
    "$binary" "${options[@]}" -max_total_time="$seconds" "$corpus" "Testing/Fuzz/corpus/$fuzzer" \
      >"$dir/$fuzzer.log" 2>&1 ||
      { tail -40 "$dir/$fuzzer.log"; failed "fuzz $fuzzer ($dir/$fuzzer.log)"; continue; }
    echo "   $fuzzer: $(grep -E '^#[0-9]+[[:space:]]+DONE' "$dir/$fuzzer.log" | tail -1)"
  done
}

for suite in asan tsan fuzz; do
  if [[ ",$sanitizers," == *,$suite,* ]]; then
    dir="$build_dir-$suite"
    echo "== sanitizers: $suite ($dir)"
    start=$SECONDS
    ("${suite}_suite" "$dir") || failed "$suite: stopped early (exit status $?)"
    echo "   $suite: $((SECONDS - start)) s"
  fi
done

sanitizer_failures=()
mapfile -t sanitizer_failures <"$failures_file"
rm -f "$failures_file"
if [ ${#sanitizer_failures[@]} -gt 0 ]; then
  echo "== sanitizers FAILED (this script exits nonzero after the Release suite):"
  printf '   %s\n' "${sanitizer_failures[@]}"
elif [ -n "$sanitizers" ]; then
  echo "== sanitizers: passed"
fi

#------------------------------------------------------------------------------
# The ParaView plugin's tests (Testing/ParaView) need pvpython and ParaView's Python packages,
# which only python3-paraview ships; it cannot be installed beside python3-vtk9 (both own
# vtkmodules/*.py: apt would remove python3-vtk9 and libvtk9-dev), so its .deb is unpacked into
# the build directory instead (Debian's own package, as apt-get download fetches it).
if [ "$mode" = test ] && [ ! -x "$build_dir/python3-paraview/usr/bin/pvpython3.11" ]; then
  echo "== unpacking python3-paraview into $build_dir/python3-paraview"
  debs="$build_dir/debs"
  mkdir -p "$debs"
  (cd "$debs" && { ls python3-paraview_*.deb >/dev/null 2>&1 ||
    apt-get download -qq python3-paraview 2>/dev/null ||
    { $sudo apt-get update -qq && apt-get download -qq python3-paraview; }; }) ||
    { echo "cannot download python3-paraview" >&2; exit 1; }
  rm -rf "$build_dir/python3-paraview"
  dpkg-deb -x "$debs"/python3-paraview_*.deb "$build_dir/python3-paraview"
fi

#------------------------------------------------------------------------------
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
  if [ ${#sanitizer_failures[@]} -eq 0 ]; then
    exec ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
  fi
  # Last, so that the output still ends with ctest's summary; the sanitizers' failure above
  # makes the exit status nonzero whatever this run gives.
  ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" || true
  exit 1
fi
