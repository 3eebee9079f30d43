set(classes
  vtkMatrixTreeProbeFilter
  vtkMatrixTreeRepresentation
  vtkMatrixTreeSurfaceSceneSource
  vtkMatrixTreeTetSceneSource
  vtkTetGenMesher)

vtk_module_add_module(MatrixTree::Filters
  CLASSES ${classes}
  SOURCES mtSceneMesh.cxx
  PRIVATE_HEADERS mtSceneMesh.h)
vtk_module_find_package(PRIVATE PACKAGE TetGen) # private to the shared library
vtk_module_link(MatrixTree::Filters PRIVATE TetGen::TetGen)
