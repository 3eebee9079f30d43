set(classes
  vtkMatrixTreeRayCastImageFilter
  vtkMatrixTreeSurfaceRayCastMapper
  vtkMatrixTreeVolumeRayCastMapper)

# Internal pieces shared by the two mappers (not wrapped, not installed).
set(private_sources
  mtCameraRays.cxx
  mtImageBlit.cxx
  mtShading.cxx
  mtTetMesh.cxx)
set(private_headers
  mtCameraRays.h
  mtImageBlit.h
  mtShading.h
  mtTetMesh.h)

vtk_module_add_module(MatrixTree::Rendering
  CLASSES ${classes}
  SOURCES ${private_sources}
  PRIVATE_HEADERS ${private_headers})
