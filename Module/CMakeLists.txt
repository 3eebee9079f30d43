include(MatrixTreeEmbed)

vtk_module_find_package(PACKAGE OpenCL)
find_package(GMP REQUIRED) # cmake/FindGMP.cmake; private to Core, not exported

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
  HEADER_DIRECTORIES
  CLASSES ${classes}
  SOURCES mtOpenCL.cxx mtOpenCLPrimitives.cxx mtExactPredicates.cxx mtMatrixTree.cxx
    mtMatrixTreeBuilder.cxx mtHostPrimitives.cxx mtMeshCheck.cxx mtTetGenTerminate.cxx
    ${embedded_sources}
  NOWRAP_HEADERS mtOpenCL.h mtOpenCLPrimitives.h mtShared.h mtExactPredicates.h mtMatrixTree.h
    mtMatrixTreeBuilder.h mtHostPrimitives.h mtMeshCheck.h
    ${shared_kernel_headers}
  PRIVATE_HEADERS ${embedded_headers})
vtk_module_link(MatrixTree::Core
  PUBLIC OpenCL::OpenCL
  PRIVATE Eigen3::Eigen TetGen::TetGen GMP::GMP)
