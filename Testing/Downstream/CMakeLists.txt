# A downstream project, as a user would write it: only find_package(MatrixTree).
cmake_minimum_required(VERSION 3.16)
project(MatrixTreeDownstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)

# The caller's own VTK components first: find_package(MatrixTree) must leave its list alone.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore IOImage)
set(caller_vtk_libraries "${VTK_LIBRARIES}")
find_package(MatrixTree REQUIRED)
if (NOT VTK_LIBRARIES STREQUAL caller_vtk_libraries)
  message(FATAL_ERROR "find_package(MatrixTree) changed the caller's VTK_LIBRARIES from "
    "'${caller_vtk_libraries}' to '${VTK_LIBRARIES}'")
endif ()

add_executable(mtDownstream main.cxx)
target_link_libraries(mtDownstream PRIVATE MatrixTree::Core)
# The umbrella target exists too and brings every module.
if (NOT TARGET MatrixTree::MatrixTree OR NOT TARGET MatrixTree::Filters)
  message(FATAL_ERROR "find_package(MatrixTree) did not provide its targets")
endif ()
