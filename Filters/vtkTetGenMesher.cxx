#include "vtkTetGenMesher.h"

#include "mtExactPredicates.h"
#include "mtMeshCheck.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkErrorCode.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#ifndef TETLIBRARY
#define TETLIBRARY // tetgen.h declares the library interface only with it
#endif
#include <tetgen.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <new>
#include <sstream>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkTetGenMesher);

//==============================================================================
namespace
{
// TetGen's error codes (tetgen.h, terminatetetgen) in words.
std::string TetGenErrorText(int code)
{
  switch (code)
  {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "the surface intersects itself";
    case 4:
      return "an input feature is smaller than TetGen's tolerance";
    case 5:
      return "two input facets are too close to each other";
    case 10:
      return "the input is invalid";
    default:
      return "unknown error";
  }
}

// The surface's polygons as facets (triangle strips split into triangles).
struct Facets
{
  std::vector<std::vector<vtkIdType>> Polygons;
  std::vector<vtkIdType> CellIds; // the input cell of each polygon
};
} // namespace

//==============================================================================
vtkTetGenMesher::vtkTetGenMesher()
{
  this->SetNumberOfInputPorts(2);
}

//------------------------------------------------------------------------------
int vtkTetGenMesher::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

//------------------------------------------------------------------------------
void vtkTetGenMesher::SetInsertedPointsConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

void vtkTetGenMesher::SetInsertedPointsData(vtkDataObject* points)
{
  this->SetInputData(1, points);
}

//------------------------------------------------------------------------------
int vtkTetGenMesher::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* surface = vtkPolyData::GetData(inputVector[0]);
  vtkPointSet* inserted = vtkPointSet::GetData(inputVector[1]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  output->Initialize();
  this->SetErrorCode(vtkErrorCode::NoError);

  // 1. Validate: everything TetGen would choke on is reported here, naming the first culprit.
  if (!surface || surface->GetNumberOfPoints() == 0 || surface->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The input surface is empty: nothing to mesh.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  const vtkIdType numPoints = surface->GetNumberOfPoints();
  {
    const std::string problem = mtCheckMesh(surface); // finite points, ids in range
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      this->SetErrorCode(vtkErrorCode::UserError);
      return 0;
    }
  }
  if (surface->GetVerts()->GetNumberOfCells() > 0 || surface->GetLines()->GetNumberOfCells() > 0)
  {
    // Cell ids of polydata count verts, then lines, then polys, then strips: cell 0 is one.
    vtkErrorMacro("The input surface has vertex or line cells (cell 0 is a "
      << (surface->GetVerts()->GetNumberOfCells() > 0 ? "vertex" : "line")
      << "); only polygons and triangle strips bound a volume.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }

  Facets facets;
  {
    vtkIdType cellId = 0; // no verts or lines: polygons come first
    auto polys = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
    for (polys->GoToFirstCell(); !polys->IsDoneWithTraversal(); polys->GoToNextCell(), ++cellId)
    {
      vtkIdType n;
      const vtkIdType* ids;
      polys->GetCurrentCell(n, ids);
      facets.Polygons.emplace_back(ids, ids + n);
      facets.CellIds.push_back(cellId);
    }
    auto strips = vtk::TakeSmartPointer(surface->GetStrips()->NewIterator());
    for (strips->GoToFirstCell(); !strips->IsDoneWithTraversal(); strips->GoToNextCell(), ++cellId)
    {
      vtkIdType n;
      const vtkIdType* ids;
      strips->GetCurrentCell(n, ids);
      for (vtkIdType k = 0; k + 2 < n; ++k)
      {
        // Alternate the winding so every triangle of the strip keeps the strip's orientation.
        if (k % 2 == 0)
        {
          facets.Polygons.push_back({ ids[k], ids[k + 1], ids[k + 2] });
        }
        else
        {
          facets.Polygons.push_back({ ids[k + 1], ids[k], ids[k + 2] });
        }
        facets.CellIds.push_back(cellId);
      }
    }
  }

  // Degenerate polygons: too few corners, a repeated corner, or zero area.
  double bounds[6];
  surface->GetBounds(bounds);
  const double diagonal = std::sqrt(
    vtkMath::Distance2BetweenPoints(std::array<double, 3>{ bounds[0], bounds[2], bounds[4] }.data(),
      std::array<double, 3>{ bounds[1], bounds[3], bounds[5] }.data()));
  for (std::size_t f = 0; f < facets.Polygons.size(); ++f)
  {
    const std::vector<vtkIdType>& polygon = facets.Polygons[f];
    const vtkIdType cellId = facets.CellIds[f];
    if (polygon.size() < 3)
    {
      vtkErrorMacro("Input cell " << cellId << " is a polygon with " << polygon.size()
                                  << " points; a facet needs at least 3.");
      this->SetErrorCode(vtkErrorCode::UserError);
      return 0;
    }
    double normal[3] = { 0.0, 0.0, 0.0 }; // Newell's normal: twice the area vector
    for (std::size_t k = 0; k < polygon.size(); ++k)
    {
      const vtkIdType a = polygon[k];
      const vtkIdType b = polygon[(k + 1) % polygon.size()];
      if (a == b)
      {
        vtkErrorMacro("Input cell " << cellId << " has a repeated point id " << a << ".");
        this->SetErrorCode(vtkErrorCode::UserError);
        return 0;
      }
      double pa[3], pb[3];
      surface->GetPoint(a, pa);
      surface->GetPoint(b, pb);
      normal[0] += (pa[1] - pb[1]) * (pa[2] + pb[2]);
      normal[1] += (pa[2] - pb[2]) * (pa[0] + pb[0]);
      normal[2] += (pa[0] - pb[0]) * (pa[1] + pb[1]);
    }
    if (vtkMath::Norm(normal) <= 1e-14 * diagonal * diagonal)
    {
      vtkErrorMacro("Input cell " << cellId << " is degenerate: its area is zero.");
      this->SetErrorCode(vtkErrorCode::UserError);
      return 0;
    }
  }

  // Closed and manifold: every edge shared by exactly two polygons.
  {
    std::unordered_map<std::uint64_t, std::pair<int, vtkIdType>> edges; // count, first cell
    edges.reserve(facets.Polygons.size() * 3);
    for (std::size_t f = 0; f < facets.Polygons.size(); ++f)
    {
      const std::vector<vtkIdType>& polygon = facets.Polygons[f];
      for (std::size_t k = 0; k < polygon.size(); ++k)
      {
        std::uint64_t a = static_cast<std::uint64_t>(polygon[k]);
        std::uint64_t b = static_cast<std::uint64_t>(polygon[(k + 1) % polygon.size()]);
        if (a > b)
        {
          std::swap(a, b);
        }
        auto& entry = edges[(a << 32) | b];
        if (entry.first++ == 0)
        {
          entry.second = facets.CellIds[f];
        }
      }
    }
    for (const auto& edge : edges)
    {
      if (edge.second.first != 2)
      {
        const vtkIdType a = static_cast<vtkIdType>(edge.first >> 32);
        const vtkIdType b = static_cast<vtkIdType>(edge.first & 0xffffffffu);
        vtkErrorMacro("The input surface is not closed: edge ("
          << a << ", " << b << ") of cell " << edge.second.second << " is shared by "
          << edge.second.first
          << (edge.second.first < 2 ? " polygon (an open boundary)" : " polygons (non-manifold)")
          << "; merge coincident points (vtkCleanPolyData) or close the surface.");
        this->SetErrorCode(vtkErrorCode::UserError);
        return 0;
      }
    }
  }

  // 2. Hand the piecewise linear complex to TetGen.
  this->UpdateProgress(0.05);
  tetgenio in;
  tetgenio addin;
  tetgenio out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(numPoints);
  in.pointlist = new REAL[3 * numPoints];
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    surface->GetPoint(i, in.pointlist + 3 * i);
  }
  in.numberoffacets = static_cast<int>(facets.Polygons.size());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  in.facetmarkerlist = nullptr;
  for (int f = 0; f < in.numberoffacets; ++f)
  {
    tetgenio::facet& facet = in.facetlist[f];
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    facet.numberofholes = 0;
    facet.holelist = nullptr;
    const std::vector<vtkIdType>& polygon = facets.Polygons[f];
    facet.polygonlist[0].numberofvertices = static_cast<int>(polygon.size());
    facet.polygonlist[0].vertexlist = new int[polygon.size()];
    for (std::size_t k = 0; k < polygon.size(); ++k)
    {
      facet.polygonlist[0].vertexlist[k] = static_cast<int>(polygon[k]);
    }
  }

  std::ostringstream switches;
  switches << "pzQ";
  if (this->QualityMeshing)
  {
    switches << "q" << this->RadiusEdgeRatio;
    if (this->MinDihedralAngle > 0.0)
    {
      switches << "/" << this->MinDihedralAngle;
    }
  }
  if (this->MaximumVolume > 0.0)
  {
    switches << "a" << this->MaximumVolume;
  }
  if (this->PreserveSurface)
  {
    switches << "Y";
  }
  if (inserted && inserted->GetNumberOfPoints() > 0)
  {
    const vtkIdType numInserted = inserted->GetNumberOfPoints();
    addin.firstnumber = 0;
    addin.numberofpoints = static_cast<int>(numInserted);
    addin.pointlist = new REAL[3 * numInserted];
    for (vtkIdType i = 0; i < numInserted; ++i)
    {
      inserted->GetPoint(i, addin.pointlist + 3 * i);
      if (!std::isfinite(addin.pointlist[3 * i]) || !std::isfinite(addin.pointlist[3 * i + 1]) ||
        !std::isfinite(addin.pointlist[3 * i + 2]))
      {
        vtkErrorMacro("Inserted point " << i << " has a non-finite coordinate.");
        this->SetErrorCode(vtkErrorCode::UserError);
        return 0;
      }
    }
    switches << "i";
  }
  switches << this->ExtraSwitches;
  this->LastSwitches = switches.str();
  std::vector<char> writable(this->LastSwitches.begin(), this->LastSwitches.end());
  writable.push_back('\0');

  try
  {
    tetrahedralize(writable.data(), &in, &out, addin.numberofpoints > 0 ? &addin : nullptr);
  }
  catch (int code)
  {
    vtkErrorMacro("TetGen failed with switches '"
      << this->LastSwitches << "': " << TetGenErrorText(code) << " (TetGen error " << code << ").");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("TetGen ran out of memory with switches '" << this->LastSwitches << "'.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  catch (...)
  {
    vtkErrorMacro(
      "TetGen failed with an unknown exception (switches '" << this->LastSwitches << "').");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  this->UpdateProgress(0.9);

  if (out.numberoftetrahedra <= 0 || out.numberofcorners != 4)
  {
    vtkErrorMacro(
      "TetGen produced no linear tetrahedra (switches '" << this->LastSwitches << "').");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }

  // 3. Copy out, every tetrahedron positively oriented (exact sign).
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(out.numberofpoints);
  for (int i = 0; i < out.numberofpoints; ++i)
  {
    points->SetPoint(i, out.pointlist + 3 * i);
  }
  const vtkIdType numTets = out.numberoftetrahedra;
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfValues(numTets + 1);
  connectivity->SetNumberOfValues(4 * numTets);
  for (vtkIdType t = 0; t < numTets; ++t)
  {
    vtkIdType ids[4];
    for (int k = 0; k < 4; ++k)
    {
      ids[k] = out.tetrahedronlist[4 * t + k];
    }
    const int orientation = mtTetrahedronOrientation(out.pointlist + 3 * ids[0],
      out.pointlist + 3 * ids[1], out.pointlist + 3 * ids[2], out.pointlist + 3 * ids[3]);
    if (orientation == 0)
    {
      vtkErrorMacro("TetGen produced a flat tetrahedron (" << t << "); refusing the mesh.");
      this->SetErrorCode(vtkErrorCode::UserError);
      return 0;
    }
    if (orientation < 0)
    {
      std::swap(ids[0], ids[1]);
    }
    offsets->SetValue(t, 4 * t);
    for (int k = 0; k < 4; ++k)
    {
      connectivity->SetValue(4 * t + k, ids[k]);
    }
  }
  offsets->SetValue(numTets, 4 * numTets);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  output->SetPoints(points);
  output->SetCells(VTK_TETRA, cells);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkTetGenMesher::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Quality Meshing: " << (this->QualityMeshing ? "On" : "Off") << "\n";
  os << indent << "Radius Edge Ratio: " << this->RadiusEdgeRatio << "\n";
  os << indent << "Min Dihedral Angle: " << this->MinDihedralAngle << "\n";
  os << indent << "Maximum Volume: " << this->MaximumVolume << "\n";
  os << indent << "Preserve Surface: " << (this->PreserveSurface ? "On" : "Off") << "\n";
  os << indent << "Extra Switches: " << this->ExtraSwitches << "\n";
  os << indent << "Last Switches: " << this->LastSwitches << "\n";
}
