# libFuzzer targets (clang: -DCMAKE_CXX_COMPILER=clang++ -DMATRIXTREE_FUZZ=ON), run for a
# bounded time by quickstart.sh test. Seeds: corpus/<target>/ (small meshes, the CLI tests' bad
# inputs); a crash found becomes a regression test and a seed.
add_executable(mtFuzzMesh mtFuzzMesh.cxx)
target_link_libraries(mtFuzzMesh PRIVATE MatrixTree::Core)
add_executable(mtFuzzReaders mtFuzzReaders.cxx "${CMAKE_SOURCE_DIR}/Apps/mtCliSupport.cxx"
  "${CMAKE_SOURCE_DIR}/Apps/mtChildProcessRead.cxx")
target_include_directories(mtFuzzReaders PRIVATE "${CMAKE_SOURCE_DIR}/Apps")
target_link_libraries(mtFuzzReaders PRIVATE MatrixTree::Core VTK::IOXML VTK::IOLegacy
  VTK::IOGeometry VTK::CommonDataModel VTK::CommonMisc VTK::ParallelCore)
foreach (target IN ITEMS mtFuzzMesh mtFuzzReaders)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach ()
