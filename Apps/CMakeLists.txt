# The command-line tool: the main job (demo), device listing, and the benchmark report (bench)
# when the tests and benchmarks are built (it shares their exact references).
add_executable(matrixtree matrixtree.cxx)
target_link_libraries(matrixtree PRIVATE
  MatrixTree::Core MatrixTree::Filters MatrixTree::Rendering
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersVerdict VTK::IOXML)
set(matrixtree_autoinit_modules VTK::RenderingOpenGL2)
if (TARGET mtBenchmark)
  target_link_libraries(matrixtree PRIVATE mtBenchmark)
  target_compile_definitions(matrixtree PRIVATE MATRIXTREE_WITH_BENCHMARK)
endif ()
vtk_module_autoinit(TARGETS matrixtree MODULES ${matrixtree_autoinit_modules})
install(TARGETS matrixtree RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
