#include "vtkMatrixTreeProbeFilter.h"

#include "vtkCellData.h"
#include "vtkCharArray.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkHexahedron.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPyramid.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVoxel.h"
#include "vtkWedge.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>
#include <vector>

vtkStandardNewMacro(vtkMatrixTreeProbeFilter);

namespace
{
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Where each probe point landed: the block, the cell, its parametric coordinates, and the
// interpolation weights of the cell's points (4 of a tetrahedron, up to 8 of a hexahedron).
struct Hit
{
  int Block = -1;
  vtkIdType Cell = -1;
  double R[3] = { 0, 0, 0 };
  double W[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
};

// The interpolation weights of a linear cell at parametric coordinates r (VTK's functions).
void InterpolationWeights(int type, const double r[3], double* w)
{
  double pcoords[3] = { r[0], r[1], r[2] };
  switch (type)
  {
    case VTK_PYRAMID:
      vtkPyramid::InterpolationFunctions(pcoords, w);
      break;
    case VTK_WEDGE:
      vtkWedge::InterpolationFunctions(pcoords, w);
      break;
    case VTK_HEXAHEDRON:
      vtkHexahedron::InterpolationFunctions(pcoords, w);
      break;
    case VTK_VOXEL:
      vtkVoxel::InterpolationFunctions(pcoords, w);
      break;
    default: // vtkTetra's
      w[0] = 1.0 - r[0] - r[1] - r[2];
      w[1] = r[0];
      w[2] = r[1];
      w[3] = r[2];
      break;
  }
}

// out[i] = sum_k w_k src[cell point k] for the points that landed in `block` (zeros
// elsewhere are left as they are: the output starts at zero). `get(point, component)` reads the
// source, `set(i, component, value)` writes the output; integers are rounded, as
// vtkDataArray::InterpolateTuple does.
template <typename Get, typename Set>
void InterpolateWith(Get get, Set set, int components, bool integral, const std::vector<Hit>& hits,
  int block, vtkUnstructuredGrid* grid)
{
  // A list per chunk: the pointer form of GetCellPoints copies into one shared temporary when
  // the cell array's storage is not shareable (32-bit ids).
  vtkSMPTools::For(0, static_cast<vtkIdType>(hits.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      vtkNew<vtkIdList> ids;
      for (vtkIdType i = b; i < e; ++i)
      {
        const Hit& h = hits[i];
        if (h.Block != block)
        {
          continue;
        }
        grid->GetCellPoints(h.Cell, ids);
        const vtkIdType n = ids->GetNumberOfIds();
        const vtkIdType* pts = ids->GetPointer(0);
        for (int c = 0; c < components; ++c)
        {
          double v = 0.0;
          for (vtkIdType k = 0; k < n; ++k)
          {
            v += h.W[k] * get(pts[k], c);
          }
          set(i, c, integral ? std::floor(v + 0.5) : v);
        }
      }
    });
}

template <typename T>
void InterpolateTyped(const T* src, T* out, int components, const std::vector<Hit>& hits, int block,
  vtkUnstructuredGrid* grid)
{
  InterpolateWith([&](vtkIdType p, int c) { return static_cast<double>(src[p * components + c]); },
    [&](vtkIdType i, int c, double v) { out[i * components + c] = static_cast<T>(v); }, components,
    std::is_integral<T>::value, hits, block, grid);
}

void Interpolate(vtkDataArray* src, vtkDataArray* out, const std::vector<Hit>& hits, int block,
  vtkUnstructuredGrid* grid)
{
  const int components = src->GetNumberOfComponents();
  if (src->HasStandardMemoryLayout() && out->HasStandardMemoryLayout() &&
    src->GetDataType() == out->GetDataType())
  {
    switch (src->GetDataType())
    {
      vtkTemplateMacro(InterpolateTyped(static_cast<const VTK_TT*>(src->GetVoidPointer(0)),
        static_cast<VTK_TT*>(out->GetVoidPointer(0)), components, hits, block, grid));
      default:
        break;
    }
    return;
  }
  // Other layouts: through doubles.
  const int type = out->GetDataType();
  InterpolateWith([&](vtkIdType p, int c) { return src->GetComponent(p, c); },
    [&](vtkIdType i, int c, double v) { out->SetComponent(i, c, v); }, components,
    type != VTK_FLOAT && type != VTK_DOUBLE, hits, block, grid);
}

// The value of the containing cell.
void CopyCellValues(vtkDataArray* src, vtkDataArray* out, const std::vector<Hit>& hits, int block)
{
  const int components = src->GetNumberOfComponents();
  vtkSMPTools::For(0, static_cast<vtkIdType>(hits.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        if (hits[i].Block == block)
        {
          for (int c = 0; c < components; ++c)
          {
            out->SetComponent(i, c, src->GetComponent(hits[i].Cell, c));
          }
        }
      }
    });
}

vtkSmartPointer<vtkDataArray> ZeroedLike(vtkDataArray* src, vtkIdType tuples)
{
  vtkSmartPointer<vtkDataArray> a = vtkSmartPointer<vtkDataArray>::Take(src->NewInstance());
  a->SetName(src->GetName());
  a->SetNumberOfComponents(src->GetNumberOfComponents());
  a->SetNumberOfTuples(tuples);
  a->Fill(0.0);
  return a;
}
} // namespace

struct vtkMatrixTreeProbeFilter::Internals
{
  std::vector<vtkSmartPointer<vtkMatrixTreeLocator>> Locators;
  std::vector<vtkMTimeType> BuildStamps;
  vtkNew<vtkIdTypeArray> ValidPoints;
  std::string LastBackend = "none";
};

//------------------------------------------------------------------------------
vtkMatrixTreeProbeFilter::vtkMatrixTreeProbeFilter()
  : LocatorPrototype(vtkSmartPointer<vtkMatrixTreeLocator>::New())
  , Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetValidPointMaskArrayName("vtkValidPointMask");
}

//------------------------------------------------------------------------------
void vtkMatrixTreeProbeFilter::SetLocatorPrototype(vtkMatrixTreeLocator* prototype)
{
  if (prototype && prototype == this->LocatorPrototype)
  {
    return;
  }
  this->LocatorPrototype =
    prototype ? prototype : vtkSmartPointer<vtkMatrixTreeLocator>::New().GetPointer();
  this->Modified();
}

vtkMatrixTreeLocator* vtkMatrixTreeProbeFilter::GetLocatorPrototype()
{
  return this->LocatorPrototype;
}

vtkMTimeType vtkMatrixTreeProbeFilter::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->LocatorPrototype->GetMTime());
}

vtkMatrixTreeProbeFilter::~vtkMatrixTreeProbeFilter()
{
  this->SetValidPointMaskArrayName(nullptr);
}

void vtkMatrixTreeProbeFilter::SetSourceData(vtkDataObject* source)
{
  this->SetInputData(1, source);
}

vtkDataObject* vtkMatrixTreeProbeFilter::GetSource()
{
  return this->GetNumberOfInputConnections(1) < 1 ? nullptr
                                                  : this->GetExecutive()->GetInputData(1, 0);
}

void vtkMatrixTreeProbeFilter::SetSourceConnection(vtkAlgorithmOutput* algOutput)
{
  this->SetInputConnection(1, algOutput);
}

vtkIdTypeArray* vtkMatrixTreeProbeFilter::GetValidPoints()
{
  return this->Internal->ValidPoints;
}

const char* vtkMatrixTreeProbeFilter::GetLastBackendUsed() const
{
  return this->Internal->LastBackend.c_str();
}

void vtkMatrixTreeProbeFilter::CopyInputStructure(vtkDataSet* input, vtkDataSet* output)
{
  output->CopyStructure(input);
  if (this->PassPointArrays)
  {
    output->GetPointData()->PassData(input->GetPointData());
  }
  if (this->PassCellArrays)
  {
    output->GetCellData()->PassData(input->GetCellData());
  }
  if (this->PassFieldArrays)
  {
    output->GetFieldData()->PassData(input->GetFieldData());
  }
}

void vtkMatrixTreeProbeFilter::GetSourcePiece(int& piece, int& pieces)
{
  piece = 0;
  pieces = 1;
}

void vtkMatrixTreeProbeFilter::SetLastBackendUsed(const char* backend)
{
  this->Internal->LastBackend = backend ? backend : "none";
}

vtkIdType vtkMatrixTreeProbeFilter::GetLocatorMemorySize()
{
  vtkIdType bytes = 0;
  for (const auto& locator : this->Internal->Locators)
  {
    if (locator)
    {
      bytes += locator->GetMemorySize() + locator->GetGeometryMemorySize();
    }
  }
  return bytes;
}

int vtkMatrixTreeProbeFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
    info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
    return 1;
  }
  return this->Superclass::FillInputPortInformation(port, info);
}

int vtkMatrixTreeProbeFilter::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The output has the input's structure (and extent).
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->CopyEntry(inInfo, vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  outInfo->CopyEntry(inInfo, vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(),
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  return 1;
}

int vtkMatrixTreeProbeFilter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The source's piece (GetSourcePiece: all of it), whatever piece of the input is asked for.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* sourceInfo = inputVector[1]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (sourceInfo)
  {
    int piece = 0, pieces = 1;
    this->GetSourcePiece(piece, pieces);
    sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece);
    sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), pieces);
    sourceInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  }
  inInfo->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  inInfo->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  inInfo->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS());
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
  {
    inInfo->CopyEntry(outInfo, vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT());
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeProbeFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkDataObject* sourceObject = vtkDataObject::GetData(inputVector[1], 0);
  vtkDataSet* output = vtkDataSet::GetData(outputVector, 0);
  Internals& in = *this->Internal;
  in.ValidPoints->Reset();
  this->SetErrorCode(vtkErrorCode::NoError);
  if (!input || !output)
  {
    vtkErrorMacro("No input to probe.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  if (!sourceObject)
  {
    vtkErrorMacro("No source to probe: set a tetrahedral vtkUnstructuredGrid (or a composite of "
                  "them) with SetSourceData or SetSourceConnection.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }

  // The source's blocks: one grid, or the leaves of a composite.
  std::vector<vtkUnstructuredGrid*> blocks;
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(sourceObject))
  {
    blocks.push_back(grid);
  }
  else if (auto* composite = vtkCompositeDataSet::SafeDownCast(sourceObject))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto* grid = vtkUnstructuredGrid::SafeDownCast(it->GetCurrentDataObject());
      if (!grid)
      {
        vtkErrorMacro(
          "Every block of the source must be a vtkUnstructuredGrid of tetrahedra; block "
          << it->GetCurrentFlatIndex() << " is a " << it->GetCurrentDataObject()->GetClassName()
          << ".");
        this->SetErrorCode(vtkErrorCode::UserError);
        return 0;
      }
      if (grid->GetNumberOfCells() > 0)
      {
        blocks.push_back(grid);
      }
    }
  }
  if (blocks.empty() || blocks[0]->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The source has no cells to probe.");
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }

  // Locators: kept between updates, each rebuilt only when its block changed.
  in.Locators.resize(blocks.size());
  in.BuildStamps.resize(blocks.size(), 0);
  const auto buildStart = Clock::now();
  bool built = false;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    if (!in.Locators[b])
    {
      in.Locators[b] = vtkSmartPointer<vtkMatrixTreeLocator>::New();
    }
    vtkMatrixTreeLocator* locator = in.Locators[b];
    locator->SetDataSet(blocks[b]);
    locator->CopySettings(this->LocatorPrototype);
    locator->BuildLocator();
    if (locator->GetNumberOfNodes() == 0)
    {
      vtkErrorMacro(
        "Cannot build a locator on source block " << b << " (see the locator's error).");
      this->SetErrorCode(vtkErrorCode::UserError);
      return 0;
    }
    if (locator->GetBuildTime() != in.BuildStamps[b])
    {
      in.BuildStamps[b] = locator->GetBuildTime();
      ++this->NumberOfLocatorBuilds;
      built = true;
    }
  }
  this->LastBuildSeconds = built ? Since(buildStart) : 0.0;
  this->UpdateProgress(0.2);

  // The probe points as one N x 3 array (a point set's own points, or a copy).
  const vtkIdType n = input->GetNumberOfPoints();
  vtkSmartPointer<vtkDataArray> points;
  auto* pointSet = vtkPointSet::SafeDownCast(input);
  if (pointSet && pointSet->GetPoints())
  {
    points = pointSet->GetPoints()->GetData();
  }
  else
  {
    auto copy = vtkSmartPointer<vtkDoubleArray>::New();
    copy->SetNumberOfComponents(3);
    copy->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      input->GetPoint(i, copy->GetPointer(3 * i));
    }
    points = copy;
  }

  // Locate: all points in the first block, the ones still outside in the next, and so on.
  const auto locateStart = Clock::now();
  std::vector<Hit> hits(n);
  std::vector<vtkIdType> pending(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    pending[i] = i;
  }
  for (std::size_t b = 0; b < blocks.size() && !pending.empty(); ++b)
  {
    vtkSmartPointer<vtkDataArray> query = points;
    if (pending.size() != static_cast<std::size_t>(n))
    {
      auto subset = vtkSmartPointer<vtkDoubleArray>::New();
      subset->SetNumberOfComponents(3);
      subset->SetNumberOfTuples(static_cast<vtkIdType>(pending.size()));
      for (std::size_t q = 0; q < pending.size(); ++q)
      {
        points->GetTuple(pending[q], subset->GetPointer(3 * static_cast<vtkIdType>(q)));
      }
      query = subset;
    }
    vtkNew<vtkIdTypeArray> cells;
    vtkNew<vtkDoubleArray> pcoords;
    in.Locators[b]->FindCellsForPoints(query, cells, pcoords);
    in.LastBackend = in.Locators[b]->GetLastBackendUsed();
    std::vector<vtkIdType> still;
    for (std::size_t q = 0; q < pending.size(); ++q)
    {
      const vtkIdType cell = cells->GetValue(static_cast<vtkIdType>(q));
      if (cell < 0)
      {
        still.push_back(pending[q]);
        continue;
      }
      Hit& h = hits[pending[q]];
      const double* r = pcoords->GetPointer(3 * static_cast<vtkIdType>(q));
      h.Block = static_cast<int>(b);
      h.Cell = cell;
      std::copy(r, r + 3, h.R);
      InterpolationWeights(blocks[b]->GetCellType(cell), r, h.W);
    }
    pending.swap(still);
    if (this->GetAbortExecute())
    {
      return 1;
    }
  }
  this->LastLocateSeconds = Since(locateStart);
  this->UpdateProgress(0.6);

  // The output: the input's structure, the probed arrays, the mask.
  const auto interpolateStart = Clock::now();
  this->CopyInputStructure(input, output);
  vtkPointData* outPD = output->GetPointData();
  vtkUnstructuredGrid* first = blocks[0];
  // Point arrays of the source (as named in the first block), then its cell arrays.
  for (int kind = 0; kind < (this->ProbeArrays ? 2 : 0); ++kind)
  {
    vtkDataSetAttributes* attributes =
      kind == 0 ? static_cast<vtkDataSetAttributes*>(first->GetPointData()) : first->GetCellData();
    for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = attributes->GetArray(a);
      if (!array || !array->GetName())
      {
        continue;
      }
      vtkSmartPointer<vtkDataArray> out = ZeroedLike(array, n);
      for (std::size_t b = 0; b < blocks.size(); ++b)
      {
        vtkDataArray* src = kind == 0 ? blocks[b]->GetPointData()->GetArray(array->GetName())
                                      : blocks[b]->GetCellData()->GetArray(array->GetName());
        if (!src || src->GetNumberOfComponents() != array->GetNumberOfComponents())
        {
          continue; // this block lacks the array: its points keep zeros
        }
        if (kind == 0)
        {
          Interpolate(src, out, hits, static_cast<int>(b), blocks[b]);
        }
        else
        {
          CopyCellValues(src, out, hits, static_cast<int>(b));
        }
      }
      if (outPD->HasArray(array->GetName()))
      {
        outPD->RemoveArray(array->GetName());
      }
      const int attribute = kind == 0 ? first->GetPointData()->IsArrayAnAttribute(a) : -1;
      outPD->AddArray(out);
      if (attribute >= 0)
      {
        outPD->SetActiveAttribute(out->GetName(), attribute);
      }
      if (this->GetAbortExecute())
      {
        return 1;
      }
    }
  }
  vtkNew<vtkCharArray> mask;
  mask->SetName(
    this->ValidPointMaskArrayName ? this->ValidPointMaskArrayName : "vtkValidPointMask");
  mask->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const bool valid = hits[i].Block >= 0;
    mask->SetValue(i, valid ? 1 : 0);
    if (valid)
    {
      in.ValidPoints->InsertNextValue(i);
    }
  }
  outPD->AddArray(mask);
  if (this->OutputCellIds)
  {
    vtkNew<vtkIdTypeArray> cellIds;
    cellIds->SetName("vtkCellId");
    cellIds->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      cellIds->SetValue(i, hits[i].Cell);
    }
    outPD->AddArray(cellIds);
    if (blocks.size() > 1)
    {
      vtkNew<vtkIntArray> blockIds;
      blockIds->SetName("vtkBlockId");
      blockIds->SetNumberOfTuples(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        blockIds->SetValue(i, hits[i].Block);
      }
      outPD->AddArray(blockIds);
    }
  }
  if (this->OutputParametricCoordinates)
  {
    vtkNew<vtkDoubleArray> parametric;
    parametric->SetName("vtkParametricCoordinates");
    parametric->SetNumberOfComponents(3);
    parametric->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      parametric->SetTypedTuple(i, hits[i].R); // (r, s, t) as located
    }
    outPD->AddArray(parametric);
  }
  this->LastInterpolateSeconds = Since(interpolateStart);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMatrixTreeProbeFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PassPointArrays: " << this->PassPointArrays << "\n";
  os << indent << "PassCellArrays: " << this->PassCellArrays << "\n";
  os << indent << "PassFieldArrays: " << this->PassFieldArrays << "\n";
  os << indent << "OutputCellIds: " << this->OutputCellIds << "\n";
  os << indent << "ProbeArrays: " << this->ProbeArrays << "\n";
  os << indent << "OutputParametricCoordinates: " << this->OutputParametricCoordinates << "\n";
  os << indent << "ValidPointMaskArrayName: "
     << (this->ValidPointMaskArrayName ? this->ValidPointMaskArrayName : "(none)") << "\n";
  os << indent << "LocatorPrototype: " << this->LocatorPrototype->GetTreeTypeAsString() << ", "
     << this->LocatorPrototype->GetPrecisionAsString() << ", "
     << this->LocatorPrototype->GetBackendAsString() << "\n";
  os << indent << "NumberOfLocatorBuilds: " << this->NumberOfLocatorBuilds << "\n";
}
