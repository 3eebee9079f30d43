set(classes
  vtkMatrixTreeImageComparison)

vtk_module_add_module(MatrixTree::Rendering
  CLASSES ${classes})
