/**
 * @file mtCellSplit.h
 * @brief Linear volume cells (pyramids, wedges, hexahedra, voxels) as tetrahedra over their own
 *        points, conforming across shared faces: the locator's and the volume mapper's one rule.
 *
 * A quadrilateral face is split along the diagonal through its vertex of smallest point id, so
 * the two cells sharing it split it alike whatever their types. The cell is the cone from its
 * vertex m of smallest point id over its faces that do not hold m (a convex cell is star-shaped
 * from any vertex); the faces that do hold m are then split through m, which is the rule, since
 * m is also their smallest. No point is added, so the tetrahedra tile the cell exactly when its
 * faces are planar, and tile the mesh without gaps or overlaps in any case.
 */
#ifndef mtCellSplit_h
#define mtCellSplit_h

#include "vtkMatrixTreeCoreModule.h" // export
#include "vtkType.h"

/** The tetrahedra a cell of this VTK type splits into: tetrahedron 1, pyramid 2, wedge 3,
 * hexahedron and voxel 6; 0 for any other type. */
VTKMATRIXTREECORE_EXPORT int mtTetrahedraPerCell(int type);

/** The dimension of a VTK cell type (0 points, 1 lines, 2 surfaces, 3 volumes), from VTK's own
 * cell classes (VTK 9.1's vtkCellTypes has no such table); 3 for a type VTK does not know. */
VTKMATRIXTREECORE_EXPORT int mtCellDimension(int type);

/** The point ids of a cell's tetrahedra (mtTetrahedraPerCell(type) of them, 4 ids each, in no
 * particular orientation) from the cell's point ids in VTK's order. */
VTKMATRIXTREECORE_EXPORT void mtSplitCell(int type, const vtkIdType* ids, vtkIdType* tets);

#endif
