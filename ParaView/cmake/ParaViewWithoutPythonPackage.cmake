#[==[
Debian 12 trap: paraview-dev's CMake package imports files of python3-paraview: the Python
extension modules (VTKPython-targets.cmake, ParaViewPython-targets.cmake) and /usr/bin/pvpython
(ParaViewTools-targets.cmake). Without python3-paraview, find_package(ParaView) stops with
"The imported target ... references the file ... but this file does not exist".
python3-paraview cannot be installed beside python3-vtk9 (both own
/usr/lib/python3/dist-packages/vtkmodules/*.py): apt removes python3-vtk9 and with it
libvtk9-dev, which MatrixTree's own build needs.

A plugin links none of those targets. For each of those export sets whose files are missing,
this declares all its targets before find_package(ParaView) (CMake's generated targets file then
sees them all defined and returns before its file check) and gives each target whose file does
exist its location. Include it before find_package(ParaView).
MATRIXTREE_PVPYTHON: a pvpython to give ParaView::pvpython (e.g. one unpacked from the
python3-paraview .deb), optional.
#]==]
set(_mt_pv_dir "${ParaView_DIR}")
if (NOT _mt_pv_dir)
  set(_mt_pv_dir "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11")
endif ()
set(_mt_prefix "/usr") # _IMPORT_PREFIX of those files (4 levels above ParaView_DIR)
foreach (_mt_set IN ITEMS vtk/VTKPython ParaViewPython ParaViewTools)
  set(_mt_targets_file "${_mt_pv_dir}/${_mt_set}-targets.cmake")
  if (NOT EXISTS "${_mt_targets_file}")
    continue ()
  endif ()
  file(GLOB _mt_config_files "${_mt_pv_dir}/${_mt_set}-targets-*.cmake")
  set(_mt_config "")
  foreach (_mt_config_file IN LISTS _mt_config_files)
    file(READ "${_mt_config_file}" _mt_text)
    string(APPEND _mt_config "${_mt_text}")
  endforeach ()
  string(REGEX MATCHALL "\\{_IMPORT_PREFIX\\}[^\"]+" _mt_files "${_mt_config}")
  set(_mt_missing OFF)
  foreach (_mt_file IN LISTS _mt_files)
    string(REPLACE "{_IMPORT_PREFIX}" "${_mt_prefix}" _mt_file "${_mt_file}")
    if (NOT EXISTS "${_mt_file}")
      set(_mt_missing ON)
      break ()
    endif ()
  endforeach ()
  if (NOT _mt_missing)
    continue ()
  endif ()
  file(STRINGS "${_mt_targets_file}" _mt_adds REGEX "^add_(library|executable)\\(")
  set(_mt_declared 0)
  set(_mt_located 0)
  foreach (_mt_add IN LISTS _mt_adds)
    if (NOT _mt_add MATCHES "^add_(library|executable)\\(([^ ]+) (.*) *IMPORTED\\)")
      continue ()
    endif ()
    set(_mt_target "${CMAKE_MATCH_2}")
    if (TARGET "${_mt_target}")
      continue ()
    endif ()
    if (CMAKE_MATCH_1 STREQUAL "library")
      separate_arguments(_mt_kind UNIX_COMMAND "${CMAKE_MATCH_3}")
      add_library("${_mt_target}" ${_mt_kind} IMPORTED)
    else ()
      add_executable("${_mt_target}" IMPORTED)
    endif ()
    math(EXPR _mt_declared "${_mt_declared} + 1")
    string(REGEX MATCH "set_target_properties\\(${_mt_target} PROPERTIES[^)]*" _mt_props
      "${_mt_config}")
    if (_mt_props MATCHES "IMPORTED_LOCATION_[A-Z]+ \"\\\$\\{_IMPORT_PREFIX\\}([^\"]+)\"")
      set(_mt_location "${_mt_prefix}${CMAKE_MATCH_1}")
      if (_mt_target STREQUAL "ParaView::pvpython" AND MATRIXTREE_PVPYTHON)
        set(_mt_location "${MATRIXTREE_PVPYTHON}")
      endif ()
      if (EXISTS "${_mt_location}")
        set_target_properties("${_mt_target}" PROPERTIES IMPORTED_LOCATION "${_mt_location}")
        math(EXPR _mt_located "${_mt_located} + 1")
      endif ()
    endif ()
  endforeach ()
  message(STATUS "ParaView without python3-paraview: ${_mt_set}-targets.cmake: "
    "${_mt_declared} targets declared here, ${_mt_located} of them with their file")
endforeach ()
foreach (_mt_var IN ITEMS pv_dir prefix set targets_file config_files config config_file text
    files file missing adds add target kind declared located props location)
  unset(_mt_${_mt_var})
endforeach ()
unset(_mt_var)

#[==[
matrixtree_paraview_fix_hierarchies(<dir>): call after find_package(ParaView). The wrapping
hierarchy files of ParaView's VTK modules (.../vtk/hierarchy/ParaView/*-hierarchy.txt, which
client-server wrapping reads) are also in python3-paraview, not in paraview-dev. Each imported
module whose hierarchy file is missing gets the one of the same name in <dir> (e.g.
usr/lib/x86_64-linux-gnu/vtk/hierarchy/ParaView of the unpacked .deb).
#]==]
function (matrixtree_paraview_fix_hierarchies dir)
  get_directory_property(targets IMPORTED_TARGETS)
  set(fixed 0)
  set(missing)
  foreach (target IN LISTS targets)
    get_target_property(hierarchy "${target}" INTERFACE_vtk_module_hierarchy)
    if (NOT hierarchy OR EXISTS "${hierarchy}")
      continue ()
    endif ()
    get_filename_component(name "${hierarchy}" NAME)
    if (EXISTS "${dir}/${name}")
      set_target_properties("${target}" PROPERTIES INTERFACE_vtk_module_hierarchy "${dir}/${name}")
      math(EXPR fixed "${fixed} + 1")
    else ()
      list(APPEND missing "${target}")
    endif ()
  endforeach ()
  message(STATUS "ParaView without python3-paraview: ${fixed} wrapping hierarchy files taken from ${dir}")
  if (missing)
    message(WARNING "No wrapping hierarchy file for: ${missing}")
  endif ()
endfunction ()
