# The plugin: MatrixTree::Core, Filters and Rendering built from the main tree's sources against
# ParaView's VTK, and the server-manager XML (the probe filter, its locator, the channel source,
# the ray-cast image filter).
paraview_add_plugin(MatrixTree
  REQUIRED_ON_SERVER
  VERSION "0.1"
  MODULES MatrixTree::Core MatrixTree::Filters MatrixTree::Rendering
  MODULE_FILES "${matrixtree_source_dir}/Module/vtk.module" "${matrixtree_source_dir}/Filters/vtk.module"
    "${matrixtree_source_dir}/Rendering/vtk.module"
  SERVER_MANAGER_XML MatrixTree.xml)
