# The command-line tool: the main job (demo), the default scene, locate, probe, render, device
# listing, and the benchmark report (bench) when the tests and benchmarks are built (it shares
# their exact references).
add_executable(matrixtree matrixtree.cxx mtCliCommands.cxx mtCliSupport.cxx mtChildProcessRead.cxx)
target_link_libraries(matrixtree PRIVATE
  MatrixTree::Core MatrixTree::Filters MatrixTree::Rendering
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersVerdict VTK::FiltersCore
  VTK::FiltersGeometry VTK::FiltersSources VTK::IOXML VTK::IOLegacy VTK::IOGeometry
  VTK::IOImage VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle VTK::FiltersGeneral VTK::ParallelCore)
set(matrixtree_autoinit_modules VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::InteractionStyle)
if (TARGET mtBenchmark)
  target_link_libraries(matrixtree PRIVATE mtBenchmark)
  target_compile_definitions(matrixtree PRIVATE MATRIXTREE_WITH_BENCHMARK)
endif ()
vtk_module_autoinit(TARGETS matrixtree MODULES ${matrixtree_autoinit_modules})
install(TARGETS matrixtree RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
