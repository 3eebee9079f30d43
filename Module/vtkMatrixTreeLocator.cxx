/*=============================================================================
  vtkMatrixTreeLocator

  The VTK class: its settings, when to build (BuildLocator, honouring MTimes and several
  threads), the build itself, the batches' entry points and the statistics. The work is done by
  its parts (mtLocatorInternals.h): BuildLocator turns the data set into primitives
  (mtLocatorGeometry.cxx: tetrahedra, or triangles from the polygons and strips of a
  vtkPolyData, checked, stored as global double for exact predicates, local double for the tree
  and the kernels, local float for float rays, tetrahedra also as float face planes) and builds
  the matrix tree over them (mtMatrixTreeBuilder, in OpenCL when a device is usable; every array
  is kept for the next build: a deforming mesh rebuilds in place). VTK's single queries are in
  vtkMatrixTreeLocatorQueries.cxx; point location and first hits go up the one certification
  ladder of mtLocatorLadder.h (fast, double, exact; mtLocatorBatch.cxx), whose tie rule
  (smallest cell id) makes every path give the same answer.
=============================================================================*/
#include "vtkMatrixTreeLocator.h"

#include "mtLocatorBatch.h"
#include "mtLocatorInternals.h"
#include "mtMeshCheck.h"

#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkMatrixTreeOpenCLContext.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

vtkStandardNewMacro(vtkMatrixTreeLocator);

using Clock = std::chrono::steady_clock;

//==============================================================================
vtkMatrixTreeLocator::vtkMatrixTreeLocator()
  : Internals(new vtkMatrixTreeLocatorInternals)
{
}

vtkMatrixTreeLocator::~vtkMatrixTreeLocator()
{
  this->FreeCellBounds(); // vtkAbstractCellLocator's destructor does not
}

//------------------------------------------------------------------------------
// Query settings: Modified() (pipelines see the change), but no rebuild (QueryChangeMTime).
template <class T>
void vtkMatrixTreeLocator::SetQuerySetting(T& setting, T value)
{
  if (value != setting)
  {
    setting = value;
    this->Modified();
    this->Internals->QueryChangeMTime = this->GetMTime();
  }
}

void vtkMatrixTreeLocator::SetPrecision(int value)
{
  this->SetQuerySetting(this->Precision, std::min(std::max(value, int(FLOAT32)), int(ADAPTIVE)));
}

void vtkMatrixTreeLocator::SetBackend(int value)
{
  this->SetQuerySetting(this->Backend, std::min(std::max(value, int(AUTO)), int(HOST)));
}

void vtkMatrixTreeLocator::SetChunkSize(vtkIdType value)
{
  this->SetQuerySetting(this->ChunkSize, std::max<vtkIdType>(value, 256));
}

//------------------------------------------------------------------------------
const char* vtkMatrixTreeLocator::GetTreeTypeAsString(int type)
{
  return mtTreeKindName(type);
}

const char* vtkMatrixTreeLocator::GetPrecisionAsString(int precision)
{
  static const char* names[] = { "float32", "float64", "adaptive" };
  return precision >= FLOAT32 && precision <= ADAPTIVE ? names[precision] : "?";
}

const char* vtkMatrixTreeLocator::GetBackendAsString(int backend)
{
  static const char* names[] = { "auto", "opencl", "host" };
  return backend >= AUTO && backend <= HOST ? names[backend] : "?";
}

vtkObjectBase* vtkMatrixTreeLocator::NewInstanceInternal() const
{
  auto* self = const_cast<vtkMatrixTreeLocator*>(this); // VTK's getters are not const
  vtkMatrixTreeLocator* copy = vtkMatrixTreeLocator::New();
  copy->CopySettings(self);
  copy->SetDebug(self->GetDebug());
  return copy;
}

void vtkMatrixTreeLocator::CopySettings(vtkMatrixTreeLocator* other)
{
  if (!other || other == this)
  {
    return;
  }
  this->SetTreeType(other->TreeType);
  this->SetLeafBudget(other->LeafBudget);
  this->SetMaxHeight(other->MaxHeight);
  this->SetBlockBits(other->BlockBits);
  this->SetPrecision(other->Precision);
  this->SetBackend(other->Backend);
  this->SetChunkSize(other->ChunkSize);
  this->SetAutomatic(other->Automatic);
  this->SetMaxLevel(other->MaxLevel);
  this->SetTolerance(other->Tolerance);
  this->SetCacheCellBounds(other->CacheCellBounds);
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::FreeSearchStructure()
{
  auto& in = *this->Internals;
  in.Tree.Clear();
  in.PrimitiveCell.clear();
  in.LeafRank.clear();
  in.Global.clear();
  in.Local.clear();
  in.LocalFloat.clear();
  in.Planes.clear();
  in.OnDevice.reset();
  in.RayGroups.Items.clear();
  for (int level = 0; level < MT_RAY_GROUP_LEVELS; ++level)
  {
    in.RayGroups.Start[level].clear();
    in.RayGroups.Boxes[level].clear();
  }
  in.RayGroups.Ready = false;
  in.Built = false;
  this->FreeCellBounds();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::BuildLocator()
{
  auto& in = *this->Internals;
  vtkDataSet* data = this->DataSet;
  if (this->UseExistingSearchStructure && in.Built)
  {
    if (data == in.BuiltFor)
    {
      return;
    }
    if (!in.WarnedExistingStructure)
    {
      // The structure names cells of another data set: queries would read out of range.
      vtkWarningMacro("UseExistingSearchStructure is on, but the data set is not the one the "
                      "structure was built for: rebuilding.");
      in.WarnedExistingStructure = true;
    }
  }
  const auto latest = [&]
  { return std::max(this->GetMTime(), data ? data->GetMTime() : vtkMTimeType(0)); };
  if (in.VerifiedFor.load() == data && in.VerifiedAt.load() == latest())
  {
    return; // nothing changed since the last look: no lock on the query path
  }
  std::lock_guard<std::mutex> lock(in.BuildMutex);
  if (in.VerifiedFor.load() == data && in.VerifiedAt.load() == latest())
  {
    return; // another thread has just built it
  }
  if (!(in.Built && data == in.BuiltFor && data && this->BuildTime > data->GetMTime() &&
        (this->BuildTime > this->MTime ||
          (this->MTime == in.QueryChangeMTime && in.BuiltSettings == this->StructureSettings()))))
  {
    // Something that shapes the structure changed since the build (the locator's other
    // settings, Precision between FLOAT32 and ADAPTIVE, Backend when the built one serves,
    // apply to queries only).
    this->Build();
  }
  in.VerifiedAt = latest();
  in.VerifiedFor = data;
}

void vtkMatrixTreeLocator::ForceBuildLocator()
{
  auto& in = *this->Internals;
  std::lock_guard<std::mutex> lock(in.BuildMutex);
  this->Build();
  in.VerifiedAt = std::max(this->GetMTime(), this->DataSet ? this->DataSet->GetMTime() : 0);
  in.VerifiedFor = this->DataSet;
}

std::array<int, 8> vtkMatrixTreeLocator::StructureSettings() const
{
  // What shapes the tree: its kind, budget, height, blocks and whether its margin covers float
  // queries. (The backend does not: both build the same tree.)
  return { this->TreeType, this->LeafBudget, this->MaxHeight, this->BlockBits,
    this->Precision != FLOAT64, this->Automatic ? 0 : this->MaxLevel + 1, 0, 0 };
}

bool vtkMatrixTreeLocator::UseOpenCL() const
{
  // AUTO picks by measurement (docs/benchmarks.md): on a CPU device (PoCL) the host runs the
  // same shared code faster (1M tetrahedra: build 3.5 s host against 7.6 s PoCL, 1M points
  // 0.23 s against 0.27 s), so OpenCL is used on GPUs and other accelerators; OPENCL forces it.
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  return context->IsUsable() &&
    (this->Backend == OPENCL || (this->Backend == AUTO && context->GetDeviceType() != "CPU"));
}

bool vtkMatrixTreeLocator::EnsureBuilt()
{
  this->BuildLocator();
  return this->Internals->Built;
}

//------------------------------------------------------------------------------
bool vtkMatrixTreeLocator::Build()
{
  auto& in = *this->Internals;
  ++in.Builds;
  this->FreeSearchStructure();
  in.Allocations = 0;
  const auto start = Clock::now();
  vtkDataSet* data = this->DataSet;
  if (!data)
  {
    vtkErrorMacro("No data set to build a matrix tree over (SetDataSet).");
    return false;
  }
  vtkPolyData* surface = vtkPolyData::SafeDownCast(data);
  vtkUnstructuredGrid* volume = vtkUnstructuredGrid::SafeDownCast(data);
  if (!surface && !volume)
  {
    vtkErrorMacro("vtkMatrixTreeLocator needs a vtkPolyData of triangles or a vtkUnstructuredGrid "
                  "of tetrahedra, not a "
      << data->GetClassName() << ".");
    return false;
  }
  const vtkIdType numCells = data->GetNumberOfCells();
  const vtkIdType numPoints = data->GetNumberOfPoints();
  if (numCells == 0 || numPoints == 0)
  {
    vtkErrorMacro("The data set is empty (" << numCells << " cells, " << numPoints
                                            << " points): nothing to locate.");
    return false;
  }
  {
    const std::string problem = mtCheckMesh(data);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      return false;
    }
    double bounds[6];
    data->GetBounds(bounds);
    const double extent =
      std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] });
    if (!(extent >= mt::MinimumExtent && extent <= mt::MaximumExtent))
    {
      vtkErrorMacro("The mesh's extent ("
        << extent << ") lies outside what the build and the certified double path handle "
        << "without over- or underflow (2^-250 = " << mt::MinimumExtent << " to 2^300 = "
        << mt::MaximumExtent << "); no search structure was built. Scale the mesh first.");
      return false;
    }
  }

  // Primitives.
  {
    const std::string problem = in.ExtractPrimitives(data);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      return false;
    }
    if (in.IgnoredCells > 0)
    {
      vtkWarningMacro("Ignored " << in.IgnoredCells << " of " << numCells
                                 << " cells: they have no volume by type (vertices, lines, "
                                    "polygons in a volume mesh). They are never returned.");
    }
    if (in.SkippedCells > 0)
    {
      // Once per build: the queries that follow never return these cells.
      vtkWarningMacro("Skipped " << in.SkippedCells << " of " << numCells << " cells: degenerate ("
                                 << (in.N == 4 ? "zero volume" : "zero area")
                                 << ", exactly; the first is cell " << in.FirstSkippedCell
                                 << "). They are never returned.");
    }
  }

  // The tree.
  mtMatrixTreeSettings settings;
  settings.Kind = this->TreeType;
  settings.LeafBudget = this->LeafBudget;
  settings.MaxHeight =
    this->MaxHeight > 0 ? this->MaxHeight : (this->Automatic ? 0 : this->MaxLevel);
  settings.BlockBits = this->BlockBits;
  settings.FloatQueries = this->Precision != FLOAT64;
  settings.LeaveOnDevice = true; // batches read it there; host queries download it (once)
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  bool useOpenCL = this->UseOpenCL();
  const std::string problem = GetBackendProblem(this->Backend);
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return false;
  }
  const std::size_t primitives = in.PrimitiveCell.size();
  in.Fit(in.Local, in.Global.size());
  try
  {
    if (useOpenCL)
    {
      in.Builder.SetDevice(context->GetDevice());
      try
      {
        in.Builder.Build(in.Global.data(), primitives, in.N, settings,
          mtMatrixTreeBuilder::Backend::OpenCL, in.Tree, in.LeafRank, &in.Local);
      }
      catch (const mtOpenCLError& e)
      {
        if (this->Backend == OPENCL)
        {
          throw;
        }
        if (!in.WarnedOpenCL)
        {
          vtkWarningMacro("The OpenCL build failed; building on the host instead: " << e.what());
          in.WarnedOpenCL = true;
        }
        useOpenCL = false;
      }
    }
    if (!useOpenCL)
    {
      in.Builder.Build(in.Global.data(), primitives, in.N, settings,
        mtMatrixTreeBuilder::Backend::Host, in.Tree, in.LeafRank, &in.Local);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Building the matrix tree failed: " << e.what());
    in.Tree.Clear();
    return false;
  }
  in.BuiltWithOpenCL = useOpenCL;

  // Local coordinates (the builder left them in Local), in float for float rays, and the bounds
  // on their rounding.
  in.Allocations += in.Builder.GetNumberOfAllocations();
  if (in.N == 3)
  {
    in.Fit(in.LocalFloat, in.Local.size());
    vtkSMPTools::For(0, static_cast<vtkIdType>(in.Local.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          in.LocalFloat[i] = static_cast<float>(in.Local[i]);
        }
      });
  }
  const double extent = std::max({ in.Tree.Extent[0], in.Tree.Extent[1], in.Tree.Extent[2] });
  in.InputErrorDouble = 2.0 * mt::UnitDouble * extent;
  in.InputErrorFloat = 2.0 * (mt::UnitFloat + mt::UnitDouble) * extent;
  // The float path's certificate holds only where its arithmetic neither over- nor underflows
  // over the domain: products of up to three local coordinates, bounds of a few ulps of the
  // extent. Elsewhere queries skip it (certified double instead), never trust it.
  in.FloatCertifies = extent >= mt::MinimumFloatExtent && extent <= mt::MaximumFloatExtent;
  if (in.N == 4)
  {
    in.ComputePlanes();
  }

  if (this->CacheCellBounds)
  {
    this->StoreCellBounds();
  }
  this->Level = in.Tree.GetHeight();
  in.Built = true;
  in.BuiltFor = data;
  in.BuiltSettings = this->StructureSettings();
  in.BuildSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  this->BuildTime.Modified();
  if (this->Debug)
  {
    // In every build type (vtkDebugMacro is compiled out of release builds): with Debug on, a
    // locator says what it built, also a clone that VTK made of a prototype.
    std::ostringstream os;
    os << this->GetClassName() << " (" << static_cast<void*>(this) << "): Built a "
       << this->GetTreeTypeAsString() << " (precision " << this->GetPrecisionAsString()
       << ", backend " << this->GetBackendAsString() << ", leaf budget " << this->LeafBudget
       << ", max height " << this->MaxHeight << ") over " << primitives << " primitives of "
       << numCells << " cells in " << in.BuildSeconds << " s: " << in.Tree.Describe() << "\n";
    vtkOutputWindowDisplayDebugText(os.str().c_str());
  }

  return true;
}

//------------------------------------------------------------------------------
mtBatchSettings vtkMatrixTreeLocator::GetBatchSettings()
{
  mtBatchSettings settings;
  settings.Built = this->EnsureBuilt();
  settings.Precision = this->Precision;
  settings.ChunkSize = this->ChunkSize;
  settings.UseOpenCL = settings.Built && this->UseOpenCL();
  return settings;
}

void vtkMatrixTreeLocator::FindCellsForPoints(
  vtkDataArray* points, vtkIdTypeArray* cellIds, vtkDoubleArray* pcoords)
{
  vtkMatrixTreeLocatorInternals::BatchScope batch(*this->Internals);
  if (!cellIds)
  {
    vtkErrorMacro("FindCellsForPoints needs an output vtkIdTypeArray for the cell ids.");
    return;
  }
  mt::locator::FindCellsForPoints(this, *this->Internals, this->DataSet, this->GetBatchSettings(),
    points, cellIds, pcoords, batch.Counts);
}

void vtkMatrixTreeLocator::IntersectRays(vtkDataArray* origins, vtkDataArray* directions,
  double tMax, vtkIdTypeArray* cellIds, vtkDoubleArray* t)
{
  vtkMatrixTreeLocatorInternals::BatchScope batch(*this->Internals);
  if (!cellIds || !t)
  {
    vtkErrorMacro("IntersectRays needs output arrays for the cell ids and the hit distances.");
    return;
  }
  mt::locator::IntersectRays(this, *this->Internals, this->GetBatchSettings(), origins, directions,
    tMax, false, cellIds, t, batch.Counts);
}

void vtkMatrixTreeLocator::IntersectRaysAny(
  vtkDataArray* origins, vtkDataArray* directions, double tMax, vtkIdTypeArray* cellIds)
{
  vtkMatrixTreeLocatorInternals::BatchScope batch(*this->Internals);
  if (!cellIds)
  {
    vtkErrorMacro("IntersectRaysAny needs an output array for the cell ids.");
    return;
  }
  vtkNew<vtkDoubleArray> t;
  mt::locator::IntersectRays(this, *this->Internals, this->GetBatchSettings(), origins, directions,
    tMax, true, cellIds, t, batch.Counts);
}

//------------------------------------------------------------------------------
vtkIdType vtkMatrixTreeLocator::GetMemorySize()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetMemorySize());
}

std::string vtkMatrixTreeLocator::GetBackendProblem(int backend)
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  if (backend == OPENCL && !context->IsUsable())
  {
    return "Backend is OPENCL but no OpenCL device is usable (" + context->GetErrorMessage() +
      "); use AUTO to fall back to the host.";
  }
  return std::string();
}

vtkIdType vtkMatrixTreeLocator::GetPointerTreeMemorySize()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetPointerTreeMemorySize());
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfNodes()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetNumberOfNodes());
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfLeaves()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetNumberOfLeaves());
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfLeafItems()
{
  return static_cast<vtkIdType>(this->Internals->Tree.GetNumberOfLeafItems());
}

int vtkMatrixTreeLocator::GetTreeHeight()
{
  return this->Internals->Built ? this->Internals->Tree.GetHeight() : -1;
}

double vtkMatrixTreeLocator::GetLastBuildTime()
{
  return this->Internals->BuildSeconds;
}

vtkIdType vtkMatrixTreeLocator::GetGeometryMemorySize()
{
  const auto& in = *this->Internals;
  return static_cast<vtkIdType>(sizeof(double) * (in.Global.size() + in.Local.size()) +
    sizeof(float) * in.LocalFloat.size() + in.RayGroupsMemorySize() +
    sizeof(vtkIdType) * in.PrimitiveCell.size());
}

int vtkMatrixTreeLocator::GetLastBuildAllocations() const
{
  return this->Internals->Allocations;
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfSkippedCells() const
{
  return this->Internals->SkippedCells;
}

vtkIdType vtkMatrixTreeLocator::GetNumberOfBuilds() const
{
  return this->Internals->Builds;
}

vtkIdType vtkMatrixTreeLocator::GetLastCertifiedFloat() const
{
  return this->Internals->GetLastBatch().CertifiedFloat;
}

vtkIdType vtkMatrixTreeLocator::GetLastRedoneInDouble() const
{
  return this->Internals->GetLastBatch().RedoneInDouble;
}

vtkIdType vtkMatrixTreeLocator::GetLastDecidedExactly() const
{
  return this->Internals->GetLastBatch().DecidedExactly;
}

vtkIdType vtkMatrixTreeLocator::GetLastNodeLookups() const
{
  return this->Internals->GetLastBatch().Lookups;
}

vtkIdType vtkMatrixTreeLocator::GetLastPrimitiveTests() const
{
  return this->Internals->GetLastBatch().PrimitiveTests;
}

const char* vtkMatrixTreeLocator::GetLastBackendUsed() const
{
  return this->Internals->GetLastBatch().Backend;
}

bool vtkMatrixTreeLocator::GetBuiltWithOpenCL() const
{
  return this->Internals->BuiltWithOpenCL;
}

int vtkMatrixTreeLocator::GetNumberOfTreeTransfers() const
{
  return this->Internals->Tree.GetNumberOfTransfers();
}

//------------------------------------------------------------------------------
void vtkMatrixTreeLocator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Tree Type: " << this->GetTreeTypeAsString() << "\n";
  os << indent << "Precision: " << this->GetPrecisionAsString() << "\n";
  os << indent << "Backend: " << this->GetBackendAsString() << "\n";
  os << indent << "Leaf Budget: " << this->LeafBudget << (this->LeafBudget ? "" : " (automatic)")
     << "\n";
  os << indent << "Max Height: " << this->MaxHeight << (this->MaxHeight ? "" : " (automatic)")
     << "\n";
  os << indent << "Block Bits: " << this->BlockBits << "\n";
  os << indent << "Chunk Size: " << this->ChunkSize << "\n";
  const auto& in = *this->Internals;
  if (in.Built)
  {
    os << indent << "Tree: " << in.Tree.Describe() << "\n";
    os << indent << "Built With OpenCL: " << (in.BuiltWithOpenCL ? "On" : "Off") << "\n";
    os << indent << "Build Time: " << in.BuildSeconds << " s\n";
  }
  else
  {
    os << indent << "Tree: (none)\n";
  }
  os << indent << "Skipped Cells: " << in.SkippedCells;
  if (in.SkippedCells > 0)
  {
    os << " (degenerate; the first is cell " << in.FirstSkippedCell << ")";
  }
  os << "\n";
  const auto last = in.GetLastBatch();
  os << indent << "Last Batch: " << last.Backend << ", certified in float " << last.CertifiedFloat
     << ", redone in double " << last.RedoneInDouble << ", decided exactly " << last.DecidedExactly
     << "\n";
}
