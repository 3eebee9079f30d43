# A downstream project, as a user would write it: only find_package(MatrixTree).
cmake_minimum_required(VERSION 3.16)
project(MatrixTreeDownstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(MatrixTree REQUIRED)

add_executable(mtDownstream main.cxx)
target_link_libraries(mtDownstream PRIVATE MatrixTree::Core)
# The umbrella target exists too and brings every module.
if (NOT TARGET MatrixTree::MatrixTree OR NOT TARGET MatrixTree::Filters)
  message(FATAL_ERROR "find_package(MatrixTree) did not provide its targets")
endif ()
