#------------------------------------------------------------------------------
# Distributed probing under mpirun at 1, 2 and 4 ranks (oversubscribed on a small machine;
# loopback only). Label `mpi`: the Release suite runs them, not the sanitized ones (Open MPI is
# not instrumented, and its own allocations at exit would be reported as leaks).
find_package(MPI REQUIRED COMPONENTS C)
add_executable(TestPProbeFilter TestPProbeFilter.cxx)
target_link_libraries(TestPProbeFilter PRIVATE mtTestSupport MatrixTree::FiltersParallel
  VTK::ParallelMPI VTK::FiltersParallel VTK::FiltersParallelGeometry GTest::gtest)

# Open MPI refuses more ranks than cores, and root, unless told; other launchers need neither.
set(matrixtree_mpiexec_flags)
set(matrixtree_mpi_environment)
execute_process(COMMAND "${MPIEXEC_EXECUTABLE}" --version OUTPUT_VARIABLE mpiexec_version
  ERROR_QUIET)
if (mpiexec_version MATCHES "Open MPI|OpenRTE")
  set(matrixtree_mpiexec_flags --oversubscribe)
  set(matrixtree_mpi_environment OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo)
endif ()
set(MATRIXTREE_MPIEXEC "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} CACHE INTERNAL "")
set(MATRIXTREE_MPIEXEC_FLAGS ${matrixtree_mpiexec_flags} CACHE INTERNAL "")
set(MATRIXTREE_MPI_ENVIRONMENT ${matrixtree_mpi_environment} CACHE INTERNAL "")

foreach (ranks IN ITEMS 1 2 4)
  add_test(NAME MPI.PProbeFilter.Ranks${ranks}
    COMMAND ${MATRIXTREE_MPIEXEC} ${ranks} ${MATRIXTREE_MPIEXEC_FLAGS}
      $<TARGET_FILE:TestPProbeFilter>)
  set_tests_properties(MPI.PProbeFilter.Ranks${ranks} PROPERTIES
    ENVIRONMENT "${MATRIXTREE_MPI_ENVIRONMENT}" LABELS mpi PROCESSORS ${ranks} TIMEOUT 600)
endforeach ()
