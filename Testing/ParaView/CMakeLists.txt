# The ParaView 5.11 plugin (ParaView/): configured and built against ParaView's own VTK 9.2 by two
# test fixtures (as the downstream build is), then paraview_probe_channel.py under pvpython and
# pvbatch, and a render-view screenshot under Xvfb. Label paraview.
#
# Needs paraview and paraview-dev (Debian), and python3-paraview unpacked under
# MATRIXTREE_PARAVIEW_PYTHON_ROOT, since it cannot be installed beside python3-vtk9
# (ParaView/cmake/ParaViewWithoutPythonPackage.cmake): quickstart.sh does both. Where either is
# missing, these tests are left out with a message, unless MATRIXTREE_TEST_PARAVIEW is ON.
set(MATRIXTREE_PARAVIEW_PYTHON_ROOT "${CMAKE_BINARY_DIR}/python3-paraview" CACHE PATH
  "Where python3-paraview's .deb is unpacked (quickstart.sh test does it)")
set(MATRIXTREE_TEST_PARAVIEW AUTO CACHE STRING
  "Test the ParaView plugin: AUTO (when ParaView and the unpacked python3-paraview are there), ON, OFF")
set(paraview_config "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/paraview-config.cmake")
set(pvpython "${MATRIXTREE_PARAVIEW_PYTHON_ROOT}/usr/bin/pvpython3.11")
find_program(MATRIXTREE_PVBATCH pvbatch)
set(paraview_missing)
foreach (needed IN ITEMS "${paraview_config}" "${pvpython}")
  if (NOT EXISTS "${needed}")
    list(APPEND paraview_missing "${needed}")
  endif ()
endforeach ()
if (NOT MATRIXTREE_PVBATCH)
  list(APPEND paraview_missing pvbatch)
endif ()
if (MATRIXTREE_TEST_PARAVIEW STREQUAL "OFF" OR
    (MATRIXTREE_TEST_PARAVIEW STREQUAL "AUTO" AND paraview_missing))
  message(STATUS "ParaView plugin tests: off (missing: ${paraview_missing}; quickstart.sh test "
    "installs paraview-dev and unpacks python3-paraview)")
  return ()
endif ()
if (paraview_missing)
  message(FATAL_ERROR "MATRIXTREE_TEST_PARAVIEW is ON but these are missing: ${paraview_missing}")
endif ()
message(STATUS "ParaView plugin tests: on (${pvpython}, ${MATRIXTREE_PVBATCH})")

set(plugin_build "${CMAKE_BINARY_DIR}/Testing/paraview-plugin")
set(plugin "${plugin_build}/lib/paraview-5.11/plugins/MatrixTree/MatrixTree.so")
set(script "${CMAKE_CURRENT_SOURCE_DIR}/paraview_probe_channel.py")
add_test(NAME ParaView.PluginConfigure
  COMMAND "${CMAKE_COMMAND}" -S "${PROJECT_SOURCE_DIR}/ParaView" -B "${plugin_build}"
    -DCMAKE_BUILD_TYPE=Release "-DMATRIXTREE_PARAVIEW_PYTHON_ROOT=${MATRIXTREE_PARAVIEW_PYTHON_ROOT}")
add_test(NAME ParaView.PluginBuild
  COMMAND "${CMAKE_COMMAND}" --build "${plugin_build}" --parallel 2)
# pvpython finds its Python packages beside it; /usr/bin/pvbatch would import Debian's VTK 9.1
# vtkmodules without them on PYTHONPATH.
add_test(NAME ParaView.PvpythonProbesTheChannel COMMAND "${pvpython}" "${script}" --plugin "${plugin}")
add_test(NAME ParaView.PvbatchProbesTheHybridChannel
  COMMAND "${MATRIXTREE_PVBATCH}" "${script}" --plugin "${plugin}" --hybrid)
set_tests_properties(ParaView.PvbatchProbesTheHybridChannel PROPERTIES
  ENVIRONMENT "PYTHONPATH=${MATRIXTREE_PARAVIEW_PYTHON_ROOT}/usr/lib/python3/dist-packages")
# Debian's ParaView renders through X only.
add_test(NAME ParaView.RenderViewScreenshot
  COMMAND "${MATRIXTREE_XVFB_RUN}" "${pvpython}" "${script}" --plugin "${plugin}" --cells 100000
    --screenshot "${MATRIXTREE_TEST_OUTPUT_DIR}/paraview-probe.png")
set_tests_properties(ParaView.PluginConfigure PROPERTIES FIXTURES_SETUP paraview_configured)
set_tests_properties(ParaView.PluginBuild PROPERTIES
  FIXTURES_REQUIRED paraview_configured FIXTURES_SETUP paraview_plugin TIMEOUT 900)
set_tests_properties(ParaView.PvpythonProbesTheChannel ParaView.PvbatchProbesTheHybridChannel
  ParaView.RenderViewScreenshot PROPERTIES FIXTURES_REQUIRED paraview_plugin
  FAIL_REGULAR_EXPRESSION "FAIL ")
set_tests_properties(ParaView.PluginConfigure ParaView.PluginBuild
  ParaView.PvpythonProbesTheChannel ParaView.PvbatchProbesTheHybridChannel
  ParaView.RenderViewScreenshot PROPERTIES LABELS paraview)
set_tests_properties(ParaView.RenderViewScreenshot PROPERTIES RESOURCE_LOCK xvfb)
