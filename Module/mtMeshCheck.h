/**
 * @file mtMeshCheck.h
 * @brief The checks every entry point runs once on a mesh before any work on it.
 *
 * The locator's build, the volume mapper's mesh, the probe filter's source and the CLI (before
 * any VTK filter sees the mesh) call mtCheckMesh. VTK's own filters and BuildCells trust the
 * connectivity and arrays they are given: a point id out of range, a cell with too few ids or a
 * short data array makes them read out of bounds. After this check every cell's ids name
 * existing points, every cell of a fixed size has that many ids, every array covers its points
 * or cells and every coordinate is finite, so that what follows may rely on it.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtMeshCheck_h
#define mtMeshCheck_h

#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <string>

class vtkDataSet;

/** What is wrong with a vtkPolyData's or vtkUnstructuredGrid's points and cells, naming the
 * first bad cell or point; an empty string when nothing is. Checks, in parallel: a points
 * object when there are cells, finite coordinates, point and cell data arrays as long as the
 * points and cells, every point id in range, the number of ids of every cell right for its type
 * (4 for a tetrahedron, at least 3 for a polygon, ...). Other
 * data set types (image data, structured grids) cannot hold bad connectivity and pass. Cell
 * types are not judged here: which ones a caller accepts is its own rule. */
VTKMATRIXTREECORE_EXPORT std::string mtCheckMesh(vtkDataSet* data);

#endif
