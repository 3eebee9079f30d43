#include "mtTetMesh.h"

#include "mtCellSplit.h"

#include "mtMeshCheck.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkIdTypeArray.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>

namespace
{
struct FaceKey
{
  std::array<vtkIdType, 3> V;
  vtkIdType Id; // tet * 4 + face
  bool operator<(const FaceKey& o) const { return this->V < o.V; }
};
} // namespace

bool mtTetMesh::Build(vtkUnstructuredGrid* grid, std::string& error)
{
  const vtkIdType cells = grid ? grid->GetNumberOfCells() : 0;
  if (cells == 0 || !grid->GetPoints())
  {
    error = "the input has no cells.";
    return false;
  }
  error = mtCheckMesh(grid); // ids in range, four per tetrahedron: the copy below relies on it
  if (!error.empty())
  {
    return false;
  }
  // Linear volume cells as tetrahedra (mtCellSplit.h: the locator's conforming rule), each
  // remembering its cell; cells of lower dimension are left out, other cells refused.
  vtkIdType total = 0, unsupported = 0, firstBad = -1;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    const int type = grid->GetCellType(c);
    const int count = mtTetrahedraPerCell(type);
    if (count == 0 && mtCellDimension(type) == 3 && unsupported++ == 0)
    {
      firstBad = c;
    }
    total += count;
  }
  if (unsupported)
  {
    error = std::to_string(unsupported) + " of " + std::to_string(cells) +
      " cells are not linear volume cells (cell " + std::to_string(firstBad) + " has VTK type " +
      std::to_string(grid->GetCellType(firstBad)) +
      "); tetrahedra, pyramids, wedges, hexahedra and voxels are; tetrahedralize others first, "
      "e.g. with vtkDataSetTriangleFilter.";
    return false;
  }
  if (total == 0)
  {
    error = "the input has no volume cells.";
    return false;
  }
  this->Tets.resize(4 * total);
  this->TetCells.resize(total);
  vtkIdType at = 0;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    const int type = grid->GetCellType(c);
    const int count = mtTetrahedraPerCell(type);
    if (count == 0)
    {
      continue;
    }
    vtkIdType n;
    const vtkIdType* pts;
    grid->GetCellPoints(c, n, pts);
    mtSplitCell(type, pts, &this->Tets[4 * at]);
    std::fill(this->TetCells.begin() + at, this->TetCells.begin() + at + count, c);
    at += count;
  }
  const vtkIdType numTets = total;
  this->UpdatePoints(grid);

  // Faces sorted by their vertex triples: equal neighbors are the two sides of one face.
  std::vector<FaceKey> faces(4 * numTets);
  vtkSMPTools::For(0, numTets,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType t = b; t < e; ++t)
      {
        for (int f = 0; f < 4; ++f)
        {
          FaceKey& k = faces[4 * t + f];
          k.V = { this->Tets[4 * t + (f + 1) % 4], this->Tets[4 * t + (f + 2) % 4],
            this->Tets[4 * t + (f + 3) % 4] };
          std::sort(k.V.begin(), k.V.end());
          k.Id = 4 * t + f;
        }
      }
    });
  vtkSMPTools::Sort(faces.begin(), faces.end());
  this->Neighbors.assign(4 * numTets, -1);
  this->BoundaryFaces.clear();
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].V == faces[i].V)
    {
      ++j;
    }
    if (j - i == 2)
    {
      this->Neighbors[faces[i].Id] = faces[i + 1].Id / 4;
      this->Neighbors[faces[i + 1].Id] = faces[i].Id / 4;
    }
    else
    {
      // A boundary face (or a non-manifold one, shared by more than two: treated as boundary).
      for (std::size_t k = i; k < j; ++k)
      {
        this->BoundaryFaces.push_back(faces[k].Id);
      }
    }
    i = j;
  }
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact(static_cast<vtkIdType>(this->BoundaryFaces.size()),
    3 * static_cast<vtkIdType>(this->BoundaryFaces.size()));
  for (vtkIdType id : this->BoundaryFaces)
  {
    const vtkIdType t = id / 4;
    const int f = static_cast<int>(id % 4);
    const vtkIdType tri[3] = { this->Tets[4 * t + (f + 1) % 4], this->Tets[4 * t + (f + 2) % 4],
      this->Tets[4 * t + (f + 3) % 4] };
    triangles->InsertNextCell(3, tri);
  }
  this->Boundary = vtkSmartPointer<vtkPolyData>::New();
  this->Boundary->SetPoints(grid->GetPoints());
  this->Boundary->SetPolys(triangles);
  return true;
}

void mtTetMesh::UpdatePoints(vtkUnstructuredGrid* grid)
{
  vtkPoints* points = grid->GetPoints();
  this->PointCount = points->GetNumberOfPoints();
  this->Points.resize(3 * this->PointCount);
  vtkSMPTools::For(0, this->PointCount,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType p = b; p < e; ++p)
      {
        points->GetPoint(p, &this->Points[3 * p]);
      }
    });
  if (this->Boundary)
  {
    this->Boundary->SetPoints(points);
    this->Boundary->Modified();
  }
}
