cmake_minimum_required(VERSION 3.16)

# A standalone build against an installed VTK (not a VTK remote module: nothing tests that).
# VTK's MPI target needs the C language.
project(MatrixTree VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(MATRIXTREE_BUILD_TESTING "Build the tests" ON)
option(MATRIXTREE_BUILD_BENCHMARKS "Build the benchmark programs (needs Google Benchmark)" ON)
option(MATRIXTREE_WRAP_PYTHON "Wrap the modules for Python as the package `matrixtree`" ON)

#------------------------------------------------------------------------------
# Dependencies
set(matrixtree_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonSystem
  FiltersCore FiltersGeneral FiltersSources FiltersGeometry FiltersModeling FiltersVerdict
  IOCore IOLegacy IOXML IOImage IOGeometry IOPLY
  ImagingCore RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle CommonMath
  RenderingVolume RenderingVolumeOpenGL2 ParallelCore ParallelMPI FiltersParallel
  FiltersParallelGeometry IOParallelXML FiltersFlowPaths CommonTransforms)
find_package(VTK 9.1 REQUIRED COMPONENTS ${matrixtree_vtk_components})
string(REPLACE ";" " " matrixtree_vtk_public_components "${matrixtree_vtk_components}")
find_package(OpenCL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TetGen REQUIRED) # cmake/FindTetGen.cmake

# Compile every file that includes the shared host/device headers without contracting a*b+c into
# fma: the OpenCL side disables contraction too, so both sides round the same way (docs/design.md section 4).
# No trapping math either: nothing here enables floating-point traps, and without the flag GCC
# keeps a branch around every comparison of a branch-free test (mtWatertightLane, the quads of
# mtRayMeetsQuad), which then never becomes selects or vector instructions. Rounding is unchanged.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off> $<$<COMPILE_LANGUAGE:CXX>:-fno-trapping-math>)

# Sanitized builds (./quickstart.sh test builds build-asan and build-tsan with these): every
# target of this project compiles and links with -fsanitize=<list>, e.g. "address,undefined" or
# "thread". Any undefined behaviour is fatal (-fno-sanitize-recover), so a report fails its test.
# -O1 -g come after the build type's flags and win: fast enough, and readable stacks. VTK, PoCL,
# Mesa and the C++ runtime stay uninstrumented (Testing/Sanitizers/ holds their suppressions).
set(MATRIXTREE_SANITIZE "" CACHE STRING
  "Compile and link the project's targets with -fsanitize=<this> (address,undefined | thread)")
if (MATRIXTREE_SANITIZE)
  if (NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "MATRIXTREE_SANITIZE needs GCC or Clang")
  endif ()
  if (MATRIXTREE_SANITIZE MATCHES "thread" AND MATRIXTREE_SANITIZE MATCHES "address")
    message(FATAL_ERROR "MATRIXTREE_SANITIZE: thread and address cannot be combined")
  endif ()
  set(matrixtree_sanitize_flags "-fsanitize=${MATRIXTREE_SANITIZE}" -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_compile_options(${matrixtree_sanitize_flags} -O1 -g)
  add_link_options(${matrixtree_sanitize_flags})
  message(STATUS "MatrixTree: sanitized build (-fsanitize=${MATRIXTREE_SANITIZE} -O1 -g)")
endif ()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

#------------------------------------------------------------------------------
# The VTK modules: MatrixTree::Core (Module/), MatrixTree::Filters (Filters/),
# MatrixTree::FiltersParallel (FiltersParallel/), MatrixTree::Rendering (Rendering/), and the
# umbrella MatrixTree::MatrixTree over the four.
set(BUILD_SHARED_LIBS ON) # vtk_module_build of VTK 9.1 has no argument for it
set(matrixtree_cmake_destination "${CMAKE_INSTALL_LIBDIR}/cmake/MatrixTree")

vtk_module_find_modules(matrixtree_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Module"
  "${CMAKE_CURRENT_SOURCE_DIR}/Filters" "${CMAKE_CURRENT_SOURCE_DIR}/FiltersParallel"
  "${CMAKE_CURRENT_SOURCE_DIR}/Rendering")
vtk_module_scan(
  MODULE_FILES ${matrixtree_module_files}
  REQUEST_MODULES MatrixTree::Core MatrixTree::Filters MatrixTree::FiltersParallel
    MatrixTree::Rendering
  PROVIDES_MODULES matrixtree_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${matrixtree_modules}
  INSTALL_EXPORT MatrixTree
  PACKAGE MatrixTree
  CMAKE_DESTINATION "${matrixtree_cmake_destination}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/MatrixTree"
  LIBRARY_NAME_SUFFIX ""
  VERSION "${PROJECT_VERSION}"
  SOVERSION "${PROJECT_VERSION_MAJOR}")

add_library(MatrixTree INTERFACE)
add_library(MatrixTree::MatrixTree ALIAS MatrixTree)
target_link_libraries(MatrixTree INTERFACE MatrixTree::Core MatrixTree::Filters
  MatrixTree::FiltersParallel MatrixTree::Rendering)
install(TARGETS MatrixTree EXPORT MatrixTree)

#------------------------------------------------------------------------------
# Python: the package `matrixtree`
if (MATRIXTREE_WRAP_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  vtk_module_python_default_destination(matrixtree_python_destination)
  set(MATRIXTREE_PYTHON_DESTINATION "${matrixtree_python_destination}")
  vtk_module_wrap_python(
    MODULES ${matrixtree_modules}
    PYTHON_PACKAGE "matrixtree"
    CMAKE_DESTINATION "${matrixtree_cmake_destination}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    MODULE_DESTINATION "${matrixtree_python_destination}"
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF)
  add_subdirectory(Wrapping/Python)
  # `cmake --build <dir> --target matrixtree_python_modules`: the package's extension modules
  # only (the sanitized Python tests need them, not the rest of `all`).
  get_property(matrixtree_top_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
  set(matrixtree_python_modules)
  foreach (target IN LISTS matrixtree_top_targets)
    if (target MATCHES "Python$")
      list(APPEND matrixtree_python_modules ${target})
    endif ()
  endforeach ()
  add_custom_target(matrixtree_python_modules)
  add_dependencies(matrixtree_python_modules ${matrixtree_python_modules})
endif ()

#------------------------------------------------------------------------------
# CMake package for downstream projects: find_package(MatrixTree)
include(CMakePackageConfigHelpers)
# vtk_module_build exports and installs MatrixTree-targets.cmake (namespace MatrixTree::) and
# MatrixTree-vtk-module-properties.cmake; the umbrella target above joins that export set.
vtk_module_export_find_packages(
  CMAKE_DESTINATION "${matrixtree_cmake_destination}"
  FILE_NAME "MatrixTree-vtk-module-find-packages.cmake"
  MODULES ${matrixtree_modules})
configure_package_config_file(cmake/MatrixTreeConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/MatrixTreeConfig.cmake"
  INSTALL_DESTINATION "${matrixtree_cmake_destination}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/MatrixTreeConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
# TetGen, Eigen and GMP are private to the shared libraries: their Find modules stay here.
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/MatrixTreeConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/MatrixTreeConfigVersion.cmake"
  DESTINATION "${matrixtree_cmake_destination}")

#------------------------------------------------------------------------------
# The command-line tool, before Testing: the tests and matrixtree-bench link its mtCliSupport.
add_subdirectory(Apps)

if (MATRIXTREE_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif ()

# `cmake --build <dir> --target matrixtree_gtests` builds the GoogleTest executables only (what
# the sanitized test runs need; not the CLI, the benchmarks or the Python wrapping).
if (MATRIXTREE_BUILD_TESTING)
  get_property(matrixtree_testing_targets DIRECTORY Testing PROPERTY BUILDSYSTEM_TARGETS)
  get_property(matrixtree_mpi_targets DIRECTORY Testing/MPI PROPERTY BUILDSYSTEM_TARGETS)
  list(APPEND matrixtree_testing_targets ${matrixtree_mpi_targets})
  set(matrixtree_gtests)
  foreach (target IN LISTS matrixtree_testing_targets)
    get_target_property(type ${target} TYPE)
    if (type STREQUAL "EXECUTABLE" AND target MATCHES "^Test")
      list(APPEND matrixtree_gtests ${target})
    endif ()
  endforeach ()
  add_custom_target(matrixtree_gtests)
  add_dependencies(matrixtree_gtests ${matrixtree_gtests})
endif ()
