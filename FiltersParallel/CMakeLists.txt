vtk_module_add_module(MatrixTree::FiltersParallel
  CLASSES vtkMatrixTreePProbeFilter
  SOURCES mtPieceExchange.cxx mtPieceRouting.cxx
  PRIVATE_HEADERS mtPieceExchange.h mtPieceRouting.h)
