# Benchmark programs (not tests): speed figures live here, printed beside VTK's peers.
find_package(benchmark REQUIRED)

#[==[
matrixtree_add_benchmark(<name> SOURCES <file>... [LIBRARIES <lib>...])
#]==]
function (matrixtree_add_benchmark name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE mtTestSupport benchmark::benchmark ${arg_LIBRARIES})
endfunction ()

matrixtree_add_benchmark(BenchPrimitives SOURCES BenchPrimitives.cxx)
matrixtree_add_benchmark(BenchMatrixTree SOURCES BenchMatrixTree.cxx
  LIBRARIES MatrixTree::Filters VTK::FiltersGeneral VTK::CommonDataModel)

# The speed-against-error report (docs/benchmarks.md): the library mtBenchmark and the program
# matrixtree-bench that runs it (`matrixtree bench` runs that program when it is beside it). It
# links the tests' exact references, so it is built with the tests and never installed. VTK's
# charts draw its plots; vtkModifiedBSPTree is one of the peers.
find_package(VTK 9.1 REQUIRED COMPONENTS ChartsCore ViewsContext2D RenderingContext2D
  RenderingContextOpenGL2 FiltersFlowPaths IOImage ImagingCore)
add_library(mtBenchmark STATIC mtBenchReport.cxx mtBenchPlot.cxx mtBenchRender.cxx
  mtBenchEmbree.cxx mtBenchOpen3D.cxx mtBenchBuild.cxx)
target_include_directories(mtBenchmark PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# The one-shot probe's wheel peer and the Open3D peer run scripts of this directory
# (pip_vtk_probe.py, open3d_raycast.py).
target_compile_definitions(mtBenchmark PRIVATE MATRIXTREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mtBenchmark PUBLIC mtExactReference mtImageMeasures mtImageComparison
  MatrixTree::Core MatrixTree::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonSystem VTK::FiltersGeneral VTK::FiltersCore
  VTK::FiltersFlowPaths VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOImage VTK::ChartsCore
  VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2
  VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingVolume VTK::RenderingVolumeOpenGL2
  MatrixTree::Rendering VTK::FiltersCore VTK::ImagingCore)
# Embree 3 (libembree-dev) is the ray-tracing peer of the rendering section when present.
find_package(embree 3 QUIET)
if (embree_FOUND)
  target_link_libraries(mtBenchmark PRIVATE embree)
  target_compile_definitions(mtBenchmark PRIVATE MATRIXTREE_WITH_EMBREE)
else ()
  message(STATUS "MatrixTree: Embree 3 not found; the benchmark's rendering section leaves it out")
endif ()
# The plot code includes the context headers, so its translation units register the factories.
vtk_module_autoinit(TARGETS mtBenchmark MODULES VTK::RenderingOpenGL2
  VTK::RenderingContextOpenGL2 VTK::InteractionStyle VTK::RenderingVolumeOpenGL2)

# Beside `matrixtree` in the build tree's bin/, where `matrixtree bench` finds it.
add_executable(matrixtree-bench mtBenchMain.cxx)
target_link_libraries(matrixtree-bench PRIVATE mtBenchmark mtCliSupport)
vtk_module_autoinit(TARGETS matrixtree-bench MODULES VTK::RenderingOpenGL2
  VTK::RenderingContextOpenGL2 VTK::InteractionStyle VTK::RenderingVolumeOpenGL2)

# Primary rays beside Embree 3, scene by scene (the quick check of ray tracing speed).
add_executable(BenchRays BenchRays.cxx)
target_link_libraries(BenchRays PRIVATE mtBenchmark)
