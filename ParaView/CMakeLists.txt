cmake_minimum_required(VERSION 3.16)
# The ParaView 5.11 plugin MatrixTree: our modules (Core, Filters, Rendering) built against
# ParaView's own VTK 9.2 (Debian 12: paraview-dev, /usr/lib/x86_64-linux-gnu/cmake/paraview-5.11),
# with server-manager XML for the probe filter, the locator, the channel source and the ray-cast
# image filter. A project of its own: Debian's VTK 9.1 and ParaView's VTK 9.2 export the same
# target names, so they cannot meet in one CMake project. The sources are the main tree's (one
# directory up); version guards in them cover the API differences. The main build's tests
# configure and build this one (Testing/ParaView, label paraview).
project(MatrixTreeParaViewPlugin VERSION 0.1.0 LANGUAGES C CXX) # C: VTK's MPI target

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

# Never Debian's VTK 9.1: ParaView's config finds its own VTK with NO_DEFAULT_PATH.
if (VTK_DIR AND NOT VTK_DIR MATCHES "paraview")
  message(FATAL_ERROR "VTK_DIR=${VTK_DIR} is not ParaView's VTK; configure in a fresh build dir")
endif ()
# python3-paraview cannot be installed beside python3-vtk9 (cmake/ParaViewWithoutPythonPackage
# .cmake says why); quickstart.sh unpacks it into MATRIXTREE_PARAVIEW_PYTHON_ROOT instead.
set(MATRIXTREE_PARAVIEW_PYTHON_ROOT "" CACHE PATH
  "Where python3-paraview's .deb is unpacked (usr/bin/pvpython3.11, the hierarchy files)")
if (MATRIXTREE_PARAVIEW_PYTHON_ROOT)
  set(MATRIXTREE_PVPYTHON "${MATRIXTREE_PARAVIEW_PYTHON_ROOT}/usr/bin/pvpython3.11")
endif ()
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/ParaViewWithoutPythonPackage.cmake")
# Only what a server-side plugin needs: without COMPONENTS, find_package(ParaView) also asks for
# the Qt client, which needs Qt5 (qtbase5-dev, not a dependency of paraview-dev).
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
message(STATUS "ParaView ${ParaView_VERSION}, VTK ${VTK_VERSION} from ${VTK_DIR}")
# ParaView's VTK with the components our modules use (each finds its own dependencies).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel
  CommonComputationalGeometry CommonMisc CommonMath FiltersCore FiltersGeometry FiltersSources
  RenderingCore RenderingVolume RenderingOpenGL2 glew)
if (MATRIXTREE_PARAVIEW_PYTHON_ROOT)
  matrixtree_paraview_fix_hierarchies(
    "${MATRIXTREE_PARAVIEW_PYTHON_ROOT}/usr/lib/x86_64-linux-gnu/vtk/hierarchy/ParaView")
endif ()

set(matrixtree_source_dir "${CMAKE_CURRENT_SOURCE_DIR}/..")
list(APPEND CMAKE_MODULE_PATH "${matrixtree_source_dir}/cmake") # FindTetGen, MatrixTreeEmbed

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(BUILD_SHARED_LIBS ON)
# As the main project: host code rounds as the OpenCL side does (no a*b+c contraction), and
# without trapping math, so that the triangle tests' lanes are vectorized.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off> $<$<COMPILE_LANGUAGE:CXX>:-fno-trapping-math>)

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
paraview_plugin_build(
  PLUGINS ${plugins}
  AUTOLOAD ${plugins}
  LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
  PLUGINS_FILE_NAME "matrixtree.paraview.xml"
  # The plugin's help pages need Qt's help tools (qttools5-dev-tools).
  DISABLE_XML_DOCUMENTATION ON)


