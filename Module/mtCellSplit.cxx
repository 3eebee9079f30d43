// Linear volume cells as conforming tetrahedra (mtCellSplit.h).
#include "mtCellSplit.h"

#include "vtkCell.h"
#include "vtkCellType.h"
#include "vtkGenericCell.h"

#include <array>

#include <algorithm>

int mtTetrahedraPerCell(int type)
{
  switch (type)
  {
    case VTK_TETRA:
      return 1;
    case VTK_PYRAMID:
      return 2;
    case VTK_WEDGE:
      return 3;
    case VTK_HEXAHEDRON:
    case VTK_VOXEL:
      return 6;
    default:
      return 0;
  }
}

int mtCellDimension(int type)
{
  // Computed once (thread-safe static initialization), for every type id.
  static const std::array<signed char, 256> dimensions = []
  {
    std::array<signed char, 256> d{};
    for (int t = 0; t < 256; ++t)
    {
      vtkCell* cell = vtkGenericCell::InstantiateCell(t);
      d[t] = static_cast<signed char>(cell ? cell->GetCellDimension() : 3);
      if (cell)
      {
        cell->Delete();
      }
    }
    return d;
  }();
  return type >= 0 && type < 256 ? dimensions[type] : 3;
}

namespace
{
// The faces of a cell type in its local point numbering (VTK's), -1 ending a triangle; 0 faces
// for a tetrahedron (no split).
int CellFaces(int type, const int (*&faces)[4])
{
  static const int pyramid[5][4] = { { 0, 3, 2, 1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 },
    { 2, 3, 4, -1 }, { 3, 0, 4, -1 } };
  static const int wedge[5][4] = { { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1 }, { 1, 4, 5, 2 },
    { 2, 5, 3, 0 } };
  static const int hexahedron[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 },
    { 3, 7, 6, 2 }, { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };
  static const int voxel[6][4] = { { 0, 4, 6, 2 }, { 1, 3, 7, 5 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 2, 3, 1 }, { 4, 5, 7, 6 } };
  switch (type)
  {
    case VTK_PYRAMID:
      faces = pyramid;
      return 5;
    case VTK_WEDGE:
      faces = wedge;
      return 5;
    case VTK_HEXAHEDRON:
      faces = hexahedron;
      return 6;
    case VTK_VOXEL:
      faces = voxel;
      return 6;
    default:
      return 0;
  }
}

} // namespace

void mtSplitCell(int type, const vtkIdType* ids, vtkIdType* tets)
{
  const int(*faces)[4] = nullptr;
  const int numFaces = CellFaces(type, faces);
  if (numFaces == 0)
  {
    std::copy(ids, ids + 4, tets);
    return;
  }
  const int points = type == VTK_PYRAMID ? 5 : (type == VTK_WEDGE ? 6 : 8);
  int m = 0;
  for (int k = 1; k < points; ++k)
  {
    m = ids[k] < ids[m] ? k : m;
  }
  int at = 0;
  for (int f = 0; f < numFaces; ++f)
  {
    const int* face = faces[f];
    const int corners = face[3] < 0 ? 3 : 4;
    if (std::find(face, face + corners, m) != face + corners)
    {
      continue;
    }
    if (corners == 3)
    {
      const vtkIdType t[4] = { ids[m], ids[face[0]], ids[face[1]], ids[face[2]] };
      std::copy(t, t + 4, tets + 4 * at++);
      continue;
    }
    int k = 0; // the face's corner of smallest id: the diagonal goes through it
    for (int j = 1; j < 4; ++j)
    {
      k = ids[face[j]] < ids[face[k]] ? j : k;
    }
    const vtkIdType a = ids[face[k]], b = ids[face[(k + 1) % 4]], c = ids[face[(k + 2) % 4]],
                    d = ids[face[(k + 3) % 4]];
    const vtkIdType t0[4] = { ids[m], a, b, c }, t1[4] = { ids[m], a, c, d };
    std::copy(t0, t0 + 4, tets + 4 * at++);
    std::copy(t1, t1 + 4, tets + 4 * at++);
  }
}
