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

# The example (Examples/Python/distributed_probe.py) as the README runs it, checking every rank's
# output bit for bit against the serial filter: at 2 and 4 ranks on pieces made by
# vtkPDistributedDataFilter (4 ranks also write them as a .pvtu), then on 2 and 3 ranks that read
# the 4 pieces of that file piece by piece.
if (MATRIXTREE_WRAP_PYTHON)
  set(example "${PROJECT_SOURCE_DIR}/Examples/Python/distributed_probe.py")
  set(pieces "${MATRIXTREE_TEST_OUTPUT_DIR}/distributed/channel.pvtu")
  set(python_environment
    "PYTHONPATH=${CMAKE_BINARY_DIR}/${MATRIXTREE_PYTHON_DESTINATION}" ${MATRIXTREE_MPI_ENVIRONMENT})
  foreach (ranks IN ITEMS 2 4)
    set(extra)
    if (ranks EQUAL 4)
      set(extra --write-pieces "${pieces}")
    endif ()
    add_test(NAME MPI.Example.DistributedProbe.Ranks${ranks}
      COMMAND ${MATRIXTREE_MPIEXEC} ${ranks} ${MATRIXTREE_MPIEXEC_FLAGS} "${Python3_EXECUTABLE}"
        "${example}" --cells 20000 --points 20000 --check ${extra})
    set_tests_properties(MPI.Example.DistributedProbe.Ranks${ranks} PROPERTIES
      ENVIRONMENT "${python_environment}" LABELS mpi PROCESSORS ${ranks} TIMEOUT 600
      PASS_REGULAR_EXPRESSION "bit for bit the serial filter")
  endforeach ()
  set_tests_properties(MPI.Example.DistributedProbe.Ranks4 PROPERTIES
    FIXTURES_SETUP distributed_pieces)
  foreach (ranks IN ITEMS 2 3)
    add_test(NAME MPI.Example.DistributedProbe.ReadPieces.Ranks${ranks}
      COMMAND ${MATRIXTREE_MPIEXEC} ${ranks} ${MATRIXTREE_MPIEXEC_FLAGS} "${Python3_EXECUTABLE}"
        "${example}" --pvtu "${pieces}" --points 20000 --check)
    set_tests_properties(MPI.Example.DistributedProbe.ReadPieces.Ranks${ranks} PROPERTIES
      ENVIRONMENT "${python_environment}" LABELS mpi PROCESSORS ${ranks} TIMEOUT 600
      FIXTURES_REQUIRED distributed_pieces PASS_REGULAR_EXPRESSION "bit for bit the serial filter")
  endforeach ()
endif ()
