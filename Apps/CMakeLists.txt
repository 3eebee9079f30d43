# The command-line tool: the main job (demo), device listing; later locate, probe, render, bench.
add_executable(matrixtree matrixtree.cxx)
target_link_libraries(matrixtree PRIVATE
  MatrixTree::Core MatrixTree::Filters MatrixTree::Rendering
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersVerdict VTK::IOXML)
vtk_module_autoinit(TARGETS matrixtree MODULES VTK::RenderingOpenGL2)
install(TARGETS matrixtree RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
