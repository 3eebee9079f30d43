vtk_module_add_module(MatrixTree::FiltersParallel
  CLASSES vtkMatrixTreePProbeFilter)
