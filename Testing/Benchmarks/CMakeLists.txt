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
