include(MatrixTreeEmbed)

# OpenCL is public (the tests and benchmarks of this repository use mtOpenCL.h); Eigen, TetGen
# (libtet's exact predicates) and GMP are private to the shared library: not needed downstream.
vtk_module_find_package(PACKAGE OpenCL)
vtk_module_find_package(PRIVATE CONFIG_MODE PACKAGE Eigen3)
vtk_module_find_package(PRIVATE PACKAGE TetGen) # cmake/FindTetGen.cmake
find_package(GMP REQUIRED) # cmake/FindGMP.cmake

set(classes
  vtkMatrixTreeLocator
  vtkMatrixTreeOpenCLContext)

# Shared host/device headers: compiled into host code (mtShared.h) and embedded as text for
# OpenCL programs (mtSharedKernelSource()).
set(shared_kernel_headers
  Kernels/mtSharedPrelude.h
  Kernels/mtSharedReal.h
  Kernels/mtSharedLevel.h
  Kernels/mtSharedOverlap.h
  Kernels/mtSharedTree.h
  Kernels/mtSharedBuild.h
  Kernels/mtSharedQuery.h)

# OpenCL programs of the library, embedded as text.
set(kernels
  Kernels/mtScan.cl
  Kernels/mtRadixSort.cl
  Kernels/mtBuild.cl
  Kernels/mtLocate.cl)

set(embedded_sources)
set(embedded_headers)
matrixtree_embed_sources(embedded_sources embedded_headers ${shared_kernel_headers} ${kernels})

vtk_module_add_module(MatrixTree::Core
  CLASSES ${classes}
  SOURCES mtOpenCL.cxx mtOpenCLPrimitives.cxx mtExactPredicates.cxx mtMatrixTree.cxx
    mtMatrixTreeBuilder.cxx mtMatrixTreeDevice.cxx mtLocatorGeometry.cxx mtLocatorSearch.cxx
    mtLocatorBatch.cxx vtkMatrixTreeLocatorQueries.cxx mtHostPrimitives.cxx mtMeshCheck.cxx mtCellSplit.cxx mtTetGenTerminate.cxx
    ${embedded_sources}
  # Internal headers: no public header includes them, so none is installed.
  PRIVATE_HEADERS mtOpenCL.h mtOpenCLPrimitives.h mtShared.h mtExactPredicates.h mtMatrixTree.h
    mtMatrixTreeBuilder.h mtMatrixTreeDevice.h mtBuildExecutors.h mtBuildPipeline.h mtLocatorInternals.h mtLocatorLadder.h
    mtLocatorBatch.h mtPrecision.h mtHostPrimitives.h mtMeshCheck.h mtCellSplit.h
    ${shared_kernel_headers} ${embedded_headers})
vtk_module_link(MatrixTree::Core
  PUBLIC OpenCL::OpenCL
  PRIVATE Eigen3::Eigen TetGen::TetGen GMP::GMP)
