# What the command-line programs share: readers and writers by extension (VTK's readers in a
# child process), a PNG writer, argument parsing. A static library, so that `matrixtree` and the
# benchmark report `matrixtree-bench` (Testing/Benchmarks) read files alike; not installed.
add_library(mtCliSupport STATIC mtCliSupport.cxx mtChildProcessRead.cxx mtPlyReader.cxx)
target_include_directories(mtCliSupport PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(mtCliSupport
  PUBLIC VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  PRIVATE MatrixTree::Core VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOImage
    VTK::RenderingCore VTK::ParallelCore)

# The command-line tool: the main job (demo), the default scene, locate, probe, render, device
# listing. It depends on the product modules and VTK only; `matrixtree bench` runs
# matrixtree-bench when that sits beside it (a build with the tests and benchmarks).
add_executable(matrixtree matrixtree.cxx mtCliCommands.cxx mtCliRender.cxx)
target_link_libraries(matrixtree PRIVATE mtCliSupport
  MatrixTree::Core MatrixTree::Filters MatrixTree::Rendering
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersVerdict VTK::FiltersCore
  VTK::FiltersGeometry VTK::FiltersGeneral VTK::FiltersSources VTK::FiltersFlowPaths
  VTK::CommonTransforms VTK::RenderingCore
  VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
vtk_module_autoinit(TARGETS matrixtree MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::InteractionStyle)
install(TARGETS matrixtree RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
