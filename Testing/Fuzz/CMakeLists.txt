# libFuzzer targets (clang: -DCMAKE_CXX_COMPILER=clang++ -DMATRIXTREE_FUZZ=ON), run for a
# bounded time by quickstart.sh test. Seeds: corpus/<target>/ (small meshes, the CLI tests' bad
# inputs); a crash found becomes a regression test and a seed.
add_executable(mtFuzzMesh mtFuzzMesh.cxx)
target_link_libraries(mtFuzzMesh PRIVATE MatrixTree::Core)
# The CLI's readers (mtCliSupport; the fuzz build instruments every target with
# -fsanitize=fuzzer-no-link, quickstart.sh).
add_executable(mtFuzzReaders mtFuzzReaders.cxx)
target_link_libraries(mtFuzzReaders PRIVATE mtCliSupport MatrixTree::Core VTK::CommonDataModel
  VTK::CommonMisc)
foreach (target IN ITEMS mtFuzzMesh mtFuzzReaders)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach ()
