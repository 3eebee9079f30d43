# The package's __init__.py, next to the wrapped extension modules in the build tree (so that
# PYTHONPATH=<build>/<python destination> imports it) and in the install tree.
set(matrixtree_package_dir "${CMAKE_BINARY_DIR}/${MATRIXTREE_PYTHON_DESTINATION}/matrixtree")
configure_file(matrixtree/__init__.py "${matrixtree_package_dir}/__init__.py" @ONLY)
install(FILES "${matrixtree_package_dir}/__init__.py"
  DESTINATION "${MATRIXTREE_PYTHON_DESTINATION}/matrixtree")
