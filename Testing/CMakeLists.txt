#------------------------------------------------------------------------------
# Tests: GoogleTest executables discovered by ctest, Python tests run with the Python VTK uses,
# rendering tests under Xvfb (mtXvfbRun.sh), and a downstream find_package(MatrixTree) build.
find_package(GTest REQUIRED)
include(GoogleTest)
include(MatrixTreeEmbed)

set(MATRIXTREE_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/Testing/Temporary")
# Every rendering test runs under its own Xvfb through this script (see it for why).
set(MATRIXTREE_XVFB_RUN "${CMAKE_CURRENT_SOURCE_DIR}/mtXvfbRun.sh")
set(MATRIXTREE_BASELINE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Baselines")
file(MAKE_DIRECTORY "${MATRIXTREE_TEST_OUTPUT_DIR}")

# Exact references (point location by orient3d, first hits by a grid walk): shared by the tests
# and the benchmark report, so no GoogleTest here.
find_package(GMP REQUIRED) # the rational referee (cmake/FindGMP.cmake)
add_library(mtExactReference STATIC Cxx/mtExactReference.cxx)
target_include_directories(mtExactReference PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
target_link_libraries(mtExactReference PUBLIC GMP::GMP MatrixTree::Core VTK::CommonCore
  VTK::CommonDataModel)

# Differences between renderings (coverage, depth, RMSE): the mapper tests and the benchmark.
add_library(mtImageMeasures STATIC Cxx/mtImageMeasures.cxx)
target_include_directories(mtImageMeasures PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
target_link_libraries(mtImageMeasures PUBLIC VTK::RenderingCore)

# The regression-image harness (baselines, vtkImageDifference): the rendering tests and the
# benchmark's plots. Test support, so neither installed nor wrapped.
add_library(mtImageComparison STATIC Cxx/mtImageComparison.cxx)
target_include_directories(mtImageComparison PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
target_link_libraries(mtImageComparison PUBLIC VTK::CommonCore VTK::CommonDataModel
  VTK::RenderingCore PRIVATE VTK::IOImage VTK::ImagingCore)

# The scene generators (Filters) and the test helpers every test links.
add_library(mtTestSupport STATIC Cxx/mtTestSupport.cxx Cxx/mtReferenceTree.cxx)
target_include_directories(mtTestSupport PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/Cxx")
target_link_libraries(mtTestSupport PUBLIC mtExactReference MatrixTree::Core MatrixTree::Filters GTest::gtest
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersSources VTK::FiltersGeneral
  VTK::FiltersGeometry)
target_compile_definitions(mtTestSupport PUBLIC
  "MATRIXTREE_TEST_OUTPUT_DIR=\"${MATRIXTREE_TEST_OUTPUT_DIR}\""
  "MATRIXTREE_BASELINE_DIR=\"${MATRIXTREE_BASELINE_DIR}\"")

#[==[
matrixtree_add_gtest(<name> SOURCES <file>... [LIBRARIES <lib>...] [KERNELS <file.cl>...]
                     [RENDERING] [TIMEOUT <seconds>])

One GoogleTest executable whose tests ctest discovers. KERNELS are embedded as C strings
(`<basename>Source`). RENDERING runs discovery and every test under Xvfb (mtXvfbRun.sh) and registers
VTK's OpenGL factories.
#]==]
function (matrixtree_add_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "RENDERING" "TIMEOUT;FILTER" "SOURCES;LIBRARIES;KERNELS")
  set(embedded_sources)
  set(embedded_headers)
  if (arg_KERNELS)
    matrixtree_embed_sources(embedded_sources embedded_headers ${arg_KERNELS})
  endif ()
  add_executable(${name} ${arg_SOURCES} ${embedded_sources})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE mtTestSupport GTest::gtest_main ${arg_LIBRARIES})
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif ()
  set(labels unit)
  set(locks)
  if (arg_RENDERING)
    target_link_libraries(${name} PRIVATE VTK::RenderingOpenGL2 VTK::InteractionStyle
      VTK::RenderingFreeType)
    vtk_module_autoinit(TARGETS ${name} MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle
      VTK::RenderingFreeType)
    set_property(TARGET ${name} PROPERTY CROSSCOMPILING_EMULATOR ${MATRIXTREE_XVFB_RUN})
    set(labels rendering)
    set(locks RESOURCE_LOCK xvfb) # one X server at a time: fewer refused connections
  endif ()
  set(filter)
  if (arg_FILTER)
    set(filter TEST_FILTER "${arg_FILTER}")
  endif ()
  gtest_discover_tests(${name}
    ${filter}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT ${arg_TIMEOUT} LABELS ${labels} ${locks})
endfunction ()

#------------------------------------------------------------------------------
matrixtree_add_gtest(TestOpenCLRuntime SOURCES Cxx/TestOpenCLRuntime.cxx FILTER "-NoPlatform.*")
# First use of the OpenCL default from eight threads: once per process, so 100 processes.
add_executable(TestOpenCLFirstUse Cxx/TestOpenCLFirstUse.cxx)
target_link_libraries(TestOpenCLFirstUse PRIVATE MatrixTree::Core GTest::gtest_main)
add_test(NAME OpenCLRuntime.FirstUseOnEightThreads.100Processes
  COMMAND sh -c "i=0; while [ $i -lt 100 ]; do \"$0\" >/dev/null 2>&1 || exec \"$0\"; i=$((i+1)); done"
    $<TARGET_FILE:TestOpenCLFirstUse>)
set_tests_properties(OpenCLRuntime.FirstUseOnEightThreads.100Processes PROPERTIES
  LABELS unit TIMEOUT 600)
matrixtree_add_gtest(TestSharedHeaders
  SOURCES Cxx/TestSharedHeaders.cxx
  KERNELS Cxx/Kernels/mtSharedHeadersTest.cl)
matrixtree_add_gtest(TestTetGenMesher SOURCES Cxx/TestTetGenMesher.cxx)
matrixtree_add_gtest(TestMatrixTreeLocator SOURCES Cxx/TestMatrixTreeLocator.cxx
  LIBRARIES VTK::FiltersGeneral VTK::FiltersModeling TIMEOUT 1200)
matrixtree_add_gtest(TestOpenCLPrimitives SOURCES Cxx/TestOpenCLPrimitives.cxx TIMEOUT 1200)
matrixtree_add_gtest(TestMatrixTree
  SOURCES Cxx/TestMatrixTree.cxx
  KERNELS Cxx/Kernels/mtTreeQueriesTest.cl
  TIMEOUT 1200)
matrixtree_add_gtest(TestSceneSources SOURCES Cxx/TestSceneSources.cxx)
# The CLI's reads in a child process (Apps/mtChildProcessRead.cxx, in the library mtCliSupport).
matrixtree_add_gtest(TestChildProcessRead
  SOURCES Cxx/TestChildProcessRead.cxx
  LIBRARIES mtCliSupport VTK::ParallelCore)
matrixtree_add_gtest(TestProbeFilter SOURCES Cxx/TestProbeFilter.cxx
  LIBRARIES VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersFlowPaths TIMEOUT 1200)
matrixtree_add_gtest(TestMixedCells SOURCES Cxx/TestMixedCells.cxx
  LIBRARIES VTK::FiltersCore)
matrixtree_add_gtest(TestRenderingHarness
  SOURCES Cxx/TestRenderingHarness.cxx
  LIBRARIES mtImageComparison MatrixTree::Rendering VTK::RenderingCore VTK::RenderingOpenGL2 VTK::FiltersGeometry
  RENDERING)

matrixtree_add_gtest(TestRayCastMappers
  SOURCES Cxx/TestRayCastMappers.cxx
  LIBRARIES mtImageComparison mtImageMeasures MatrixTree::Rendering VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolume
    VTK::RenderingVolumeOpenGL2 VTK::FiltersGeometry VTK::FiltersCore VTK::FiltersSources VTK::IOImage
  RENDERING TIMEOUT 1200 FILTER "-RayCastMappers.OpenCLBackendWithoutADevice*")
vtk_module_autoinit(TARGETS TestRayCastMappers MODULES VTK::RenderingVolumeOpenGL2)
# The mappers under OPENCL with no OpenCL platform: a clear error, and AUTO falls back.
add_test(NAME RayCastMappers.NoOpenCLPlatform
  COMMAND ${MATRIXTREE_XVFB_RUN} $<TARGET_FILE:TestRayCastMappers>
    --gtest_filter=RayCastMappers.OpenCLBackendWithoutADeviceIsAClearError)
set_tests_properties(RayCastMappers.NoOpenCLPlatform PROPERTIES
  ENVIRONMENT "OCL_ICD_VENDORS=${CMAKE_CURRENT_BINARY_DIR}/no-icd-vendors"
  LABELS rendering RESOURCE_LOCK xvfb FAIL_REGULAR_EXPRESSION "SKIPPED")

# With no OpenCL platform at all (no ICD vendors), the runtime says why and host paths work.
add_test(NAME NoOpenCLPlatform.HostPathsStillWork
  COMMAND TestOpenCLRuntime --gtest_filter=NoPlatform.*)
set_tests_properties(NoOpenCLPlatform.HostPathsStillWork PROPERTIES
  ENVIRONMENT "OCL_ICD_VENDORS=${CMAKE_CURRENT_BINARY_DIR}/no-icd-vendors;MATRIXTREE_EXPECT_NO_OPENCL=1"
  LABELS unit)
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/no-icd-vendors")

# MATRIXTREE_OPENCL_DEVICE picks the default device (or disables OpenCL).
foreach (selection IN ITEMS cpu none)
  add_test(NAME OpenCLRuntime.EnvironmentVariable.${selection}
    COMMAND TestOpenCLRuntime --gtest_filter=OpenCLRuntime.EnvironmentVariableChoosesTheDefaultDevice)
  set_tests_properties(OpenCLRuntime.EnvironmentVariable.${selection} PROPERTIES
    ENVIRONMENT "MATRIXTREE_OPENCL_DEVICE=${selection}" LABELS unit)
endforeach ()

if (MATRIXTREE_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif ()
# libFuzzer targets: configure with clang and -DMATRIXTREE_FUZZ=ON (quickstart.sh test does).
option(MATRIXTREE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if (MATRIXTREE_FUZZ)
  add_subdirectory(Fuzz)
endif ()
add_subdirectory(CLI)
add_subdirectory(MPI)
add_subdirectory(ParaView)

#------------------------------------------------------------------------------
# Python tests: /usr/bin/python3 (the Python VTK's wrapping was built for), build-tree package.
if (MATRIXTREE_WRAP_PYTHON)
  file(GLOB python_tests "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_*.py")
  foreach (python_test IN LISTS python_tests)
    get_filename_component(test_name "${python_test}" NAME_WE)
    add_test(NAME Python.${test_name}
      COMMAND "${Python3_EXECUTABLE}" -m unittest -v "${test_name}"
      WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/Python")
    set_tests_properties(Python.${test_name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${MATRIXTREE_PYTHON_DESTINATION};MATRIXTREE_TEST_OUTPUT_DIR=${MATRIXTREE_TEST_OUTPUT_DIR}"
      LABELS python TIMEOUT 600)
  endforeach ()
  # The benchmark's aimed rays that ADAPTIVE does not hit are grazing, never leaks (exact
  # rational arithmetic decides; the script fails on a leak).
  foreach (aimed_scene IN ITEMS "torus;2000" "needles;1000")
    list(GET aimed_scene 0 aimed_name)
    add_test(NAME Python.AimedRayMissesAreNotLeaks.${aimed_name}
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/aimed_ray_misses.py"
        ${aimed_scene})
    set_tests_properties(Python.AimedRayMissesAreNotLeaks.${aimed_name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${MATRIXTREE_PYTHON_DESTINATION}"
      FAIL_REGULAR_EXPRESSION "LEAK" LABELS python TIMEOUT 600)
  endforeach ()
endif ()

#------------------------------------------------------------------------------
# A downstream project: install into a scratch prefix, then configure, build and run a project
# that only does find_package(MatrixTree) and links MatrixTree::Core.
set(downstream_prefix "${CMAKE_BINARY_DIR}/Testing/downstream-install")
# Into an emptied prefix: files an earlier install left would hide what this one installs.
add_test(NAME Downstream.Install
  COMMAND sh -c "rm -rf \"$0\" && \"$1\" --install \"$2\" --prefix \"$0\""
    "${downstream_prefix}" "${CMAKE_COMMAND}" "${CMAKE_BINARY_DIR}")
add_test(NAME Downstream.Configure
  COMMAND "${CMAKE_COMMAND}" -S "${CMAKE_CURRENT_SOURCE_DIR}/Downstream"
    -B "${CMAKE_BINARY_DIR}/Testing/downstream-build"
    "-DCMAKE_PREFIX_PATH=${downstream_prefix}" -DCMAKE_BUILD_TYPE=Release)
add_test(NAME Downstream.Build
  COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}/Testing/downstream-build")
add_test(NAME Downstream.Run
  COMMAND "${CMAKE_BINARY_DIR}/Testing/downstream-build/mtDownstream")
# What is installed: public headers, the matrixtree program, nothing from Testing/.
add_test(NAME Downstream.InstallsTheProductOnly
  COMMAND "${CMAKE_COMMAND}" "-DPREFIX=${downstream_prefix}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/Downstream/mtCheckInstall.cmake")
add_test(NAME Downstream.PythonFromInstall
  COMMAND "${Python3_EXECUTABLE}" -c
    "import matrixtree, sys; m = matrixtree.vtkTetGenMesher(); sys.exit(0 if m.GetQualityMeshing() else 1)")
set_tests_properties(Downstream.PythonFromInstall PROPERTIES
  ENVIRONMENT "PYTHONPATH=${downstream_prefix}/${MATRIXTREE_PYTHON_DESTINATION}")
set_tests_properties(Downstream.Install PROPERTIES FIXTURES_SETUP downstream_installed)
set_tests_properties(Downstream.Configure PROPERTIES
  FIXTURES_REQUIRED downstream_installed FIXTURES_SETUP downstream_configured)
set_tests_properties(Downstream.Build PROPERTIES
  FIXTURES_REQUIRED downstream_configured FIXTURES_SETUP downstream_built)
set_tests_properties(Downstream.Run PROPERTIES FIXTURES_REQUIRED downstream_built)
set_tests_properties(Downstream.PythonFromInstall Downstream.InstallsTheProductOnly PROPERTIES
  FIXTURES_REQUIRED downstream_installed)
set_tests_properties(Downstream.Install Downstream.Configure Downstream.Build Downstream.Run
  Downstream.PythonFromInstall Downstream.InstallsTheProductOnly PROPERTIES
  LABELS downstream RESOURCE_LOCK downstream)
