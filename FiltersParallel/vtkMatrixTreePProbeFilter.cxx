#include "vtkMatrixTreePProbeFilter.h"

#include "mtMeshCheck.h"
#include "mtPieceExchange.h"
#include "mtPieceRouting.h"

#include "vtkCellData.h"
#include "vtkCharArray.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMatrixTreePProbeFilter);
vtkCxxSetObjectMacro(vtkMatrixTreePProbeFilter, Controller, vtkMultiProcessController);

namespace
{
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}
} // namespace

using namespace mt::pieces;

struct vtkMatrixTreePProbeFilter::Internals
{
  vtkNew<vtkMatrixTreeProbeFilter> Local;
  // The piece sorted by global id, kept while the piece is unchanged (its locator too).
  vtkUnstructuredGrid* SortedFrom = nullptr;
  vtkMTimeType SortedStamp = 0;
  vtkSmartPointer<vtkUnstructuredGrid> Sorted;
  std::vector<long long> SortedGlobalIds;
  std::string SortedIdArray;
};

//------------------------------------------------------------------------------
vtkMatrixTreePProbeFilter::vtkMatrixTreePProbeFilter()
  : Internal(new Internals)
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkMatrixTreePProbeFilter::~vtkMatrixTreePProbeFilter()
{
  this->SetController(nullptr);
  this->SetGlobalCellIdArrayName(nullptr);
}

int vtkMatrixTreePProbeFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    // Any data object, optional: a wrong or missing piece is then this filter's error, which
    // every rank learns, rather than the executive's on one rank while the others wait.
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return this->Superclass::FillInputPortInformation(port, info);
}

void vtkMatrixTreePProbeFilter::GetSourcePiece(int& piece, int& pieces)
{
  // This rank's piece of the source: a partitioned reader reads its own.
  piece = this->Controller ? this->Controller->GetLocalProcessId() : 0;
  pieces = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
}

//------------------------------------------------------------------------------
int vtkMatrixTreePProbeFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkDataObject* source = vtkDataObject::GetData(inputVector[1], 0);
  vtkUnstructuredGrid* piece = vtkUnstructuredGrid::SafeDownCast(source);
  vtkDataSet* output = vtkDataSet::GetData(outputVector, 0);
  Internals& in = *this->Internal;
  this->SetErrorCode(vtkErrorCode::NoError);
  this->GetValidPoints()->Reset();
  this->LastNumberOfRoutedPoints = 0;
  this->LastNumberOfReceivedPoints = 0;
  this->LastBytesSent = 0;
  this->LastBytesReceived = 0;
  this->LastExchangeSeconds = 0.0;
  vtkMultiProcessController* controller = this->Controller;
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int me = controller ? controller->GetLocalProcessId() : 0;

  // A controller of one process among several launched ones: no collective can be reached
  // with the others, so this rank says so alone (each one does).
  if (ranks == 1)
  {
    const int launched = LaunchedProcesses();
    if (launched > 1)
    {
      vtkErrorMacro("This process is one of "
        << launched << " MPI processes, but the controller ("
        << (controller ? controller->GetClassName() : "none")
        << ") has one process: it would probe this process's piece only. Set a "
           "vtkMPIController (Initialize it, then SetGlobalController or SetController).");
      this->SetErrorCode(vtkErrorCode::UserError);
      return 0;
    }
  }

  // 1. Agree: each rank's verdict on its own input, then every rank judges all of them.
  const auto exchangeStart = Clock::now();
  double exchangeSeconds = 0.0;
  std::string problem;
  std::vector<long long> globalIds;
  std::string layouts;
  const bool emptyPiece = !piece || piece->GetNumberOfCells() == 0;
  if (!input || !output)
  {
    problem = "it has no input points to probe";
  }
  else if (!source)
  {
    problem = "it has no source (set this rank's piece, a vtkUnstructuredGrid, possibly empty, "
              "with SetSourceData or SetSourceConnection)";
  }
  else if (!piece)
  {
    problem = std::string("its source is a ") + source->GetClassName() +
      ": a piece is one vtkUnstructuredGrid of tetrahedra (possibly empty)";
  }
  else if (!emptyPiece)
  {
    problem = ReadGlobalIds(piece, this->GlobalCellIdArrayName, ranks, globalIds);
    if (problem.empty())
    {
      // The locator's own check (finite points, ids in range, cell sizes, array lengths), here
      // before anything reads the piece; the cell types are the locator's to judge at its build.
      problem = mtCheckMesh(piece);
    }
    layouts = this->ProbeArrays ? EncodeLayouts(ProbedArrays(piece)) : std::string();
  }
  // "E<problem>" or "<resolution> <empty> <layouts>".
  // The settings that shape the messages go in too: every rank must pack what the others unpack.
  const int layoutFlags = (this->ProbeArrays ? 1 : 0) + (this->OutputParametricCoordinates ? 2 : 0);
  std::string verdict = problem.empty()
    ? std::to_string(this->RoutingGridResolution * 4 + layoutFlags) + ' ' +
      (emptyPiece ? '1' : '0') + ' ' + layouts
    : 'E' + problem;
  std::vector<std::string> verdicts =
    AllGatherStrings(controller, verdict, this->LastBytesSent, this->LastBytesReceived);
  std::ostringstream errors;
  int reference = -1; // the first rank with a non-empty piece
  std::string referenceLayouts;
  for (int r = 0; r < ranks; ++r)
  {
    const std::string& v = verdicts[r];
    if (!v.empty() && v[0] == 'E')
    {
      errors << (errors.tellp() > 0 ? "; " : "") << "rank " << r << ": " << v.substr(1);
      continue;
    }
    std::istringstream s(v);
    int resolution = 0;
    int empty = 1;
    s >> resolution >> empty;
    if (resolution != this->RoutingGridResolution * 4 + layoutFlags)
    {
      errors << (errors.tellp() > 0 ? "; " : "") << "rank " << r
             << " has other settings (RoutingGridResolution " << resolution / 4 << ", ProbeArrays "
             << (resolution & 1) << ", OutputParametricCoordinates " << ((resolution >> 1) & 1)
             << ") than rank " << me << " (" << this->RoutingGridResolution << ", "
             << this->ProbeArrays << ", " << this->OutputParametricCoordinates
             << "): they must be the same on every rank";
      continue;
    }
    if (empty)
    {
      continue;
    }
    const std::size_t second = v.find(' ', v.find(' ') + 1);
    const std::string rest = second == std::string::npos ? std::string() : v.substr(second + 1);
    if (reference < 0)
    {
      reference = r;
      referenceLayouts = rest;
    }
    else if (rest != referenceLayouts)
    {
      errors << (errors.tellp() > 0 ? "; " : "") << "the arrays of rank " << r << "'s piece ("
             << DescribeLayouts(DecodeLayouts(rest)) << ") differ from rank " << reference << "'s ("
             << DescribeLayouts(DecodeLayouts(referenceLayouts))
             << "): every piece must carry the same point and cell arrays";
    }
  }
  if (errors.tellp() == 0 && reference < 0)
  {
    errors << "every rank's piece is empty: there are no cells to probe";
  }
  if (errors.tellp() > 0)
  {
    vtkErrorMacro("Cannot probe on rank " << me << " of " << ranks << ": " << errors.str());
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  std::vector<ArrayLayout> probed = DecodeLayouts(referenceLayouts);
  // The parametric coordinates travel as one more array, the last.
  const std::size_t parametricEntry = probed.size();
  if (this->OutputParametricCoordinates)
  {
    ArrayLayout parametric;
    parametric.Name = "vtkParametricCoordinates";
    parametric.Components = 3;
    probed.push_back(parametric);
  }
  exchangeSeconds += Since(exchangeStart);
  this->UpdateProgress(0.1);

  // This rank's piece sorted by global id (kept while the piece is unchanged).
  const std::string idArray = this->GlobalCellIdArrayName ? this->GlobalCellIdArrayName : "";
  if (!emptyPiece &&
    (in.SortedFrom != piece || in.SortedStamp != piece->GetMTime() || !in.Sorted ||
      in.SortedIdArray != idArray))
  {
    in.Sorted = SortedByGlobalId(piece, globalIds, in.SortedGlobalIds);
    in.SortedFrom = piece;
    in.SortedStamp = piece->GetMTime();
    in.SortedIdArray = idArray;
  }
  else if (emptyPiece)
  {
    in.Sorted = nullptr;
    in.SortedFrom = nullptr;
    in.SortedGlobalIds.clear();
  }

  // 2. Route: the pieces' bounds and occupied bins, gathered; each point to the pieces that can
  // hold it.
  auto routeStart = Clock::now();
  double bounds[6] = { 1, -1, 1, -1, 1, -1 }; // empty: holds nothing
  if (!emptyPiece)
  {
    // The union of the cells' bounds (a piece may hold unused points).
    bounds[0] = bounds[2] = bounds[4] = std::numeric_limits<double>::infinity();
    bounds[1] = bounds[3] = bounds[5] = -std::numeric_limits<double>::infinity();
    for (vtkIdType c = 0; c < piece->GetNumberOfCells(); ++c)
    {
      double low[3], high[3];
      CellBounds(piece, c, low, high);
      for (int a = 0; a < 3; ++a)
      {
        bounds[2 * a] = std::min(bounds[2 * a], low[a]);
        bounds[2 * a + 1] = std::max(bounds[2 * a + 1], high[a]);
      }
    }
  }
  std::vector<double> allBounds(6 * static_cast<std::size_t>(ranks));
  if (ranks > 1)
  {
    controller->GetCommunicator()->AllGather(bounds, allBounds.data(), 6);
    this->LastBytesSent += 6 * sizeof(double) * (ranks - 1);
    this->LastBytesReceived += 6 * sizeof(double) * (ranks - 1);
  }
  else
  {
    std::copy(bounds, bounds + 6, allBounds.begin());
  }
  RoutingGrid grid;
  grid.Resolution = this->RoutingGridResolution;
  double whole[6] = { 0, 0, 0, 0, 0, 0 };
  bool first = true;
  for (int r = 0; r < ranks; ++r)
  {
    const double* b = &allBounds[6 * static_cast<std::size_t>(r)];
    if (b[0] > b[1])
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      whole[2 * a] = first ? b[2 * a] : std::min(whole[2 * a], b[2 * a]);
      whole[2 * a + 1] = first ? b[2 * a + 1] : std::max(whole[2 * a + 1], b[2 * a + 1]);
    }
    first = false;
  }
  for (int a = 0; a < 3; ++a)
  {
    grid.Low[a] = whole[2 * a];
    grid.High[a] = whole[2 * a + 1];
    const double extent = grid.High[a] - grid.Low[a];
    grid.Scale[a] = extent > 0 ? grid.Resolution / extent : 0.0;
  }
  const std::size_t bitBytes = (grid.Bins() + 7) / 8;
  std::vector<unsigned char> bits =
    emptyPiece ? std::vector<unsigned char>(bitBytes, 0) : OccupiedBins(piece, grid);
  std::vector<unsigned char> allBits(bitBytes * ranks);
  if (ranks > 1)
  {
    controller->GetCommunicator()->AllGather(
      bits.data(), allBits.data(), static_cast<vtkIdType>(bitBytes));
    this->LastBytesSent += static_cast<vtkIdType>(bitBytes) * (ranks - 1);
    this->LastBytesReceived += static_cast<vtkIdType>(bitBytes) * (ranks - 1);
  }
  else
  {
    allBits = bits;
  }
  // Per bin, the ranks whose pieces cover it (compressed rows).
  std::vector<std::size_t> binStart(grid.Bins() + 1, 0);
  for (std::size_t bin = 0; bin < grid.Bins(); ++bin)
  {
    for (int r = 0; r < ranks; ++r)
    {
      binStart[bin + 1] += (allBits[r * bitBytes + (bin >> 3)] >> (bin & 7)) & 1;
    }
    binStart[bin + 1] += binStart[bin];
  }
  std::vector<int> binRanks(binStart.back());
  for (std::size_t bin = 0; bin < grid.Bins(); ++bin)
  {
    std::size_t at = binStart[bin];
    for (int r = 0; r < ranks; ++r)
    {
      if ((allBits[r * bitBytes + (bin >> 3)] >> (bin & 7)) & 1)
      {
        binRanks[at++] = r;
      }
    }
  }

  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<std::vector<vtkIdType>> routed(ranks); // local point ids sent to each rank
  std::vector<std::vector<char>> outgoing(ranks), incoming;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    input->GetPoint(i, p);
    if (!InBox(whole, p))
    {
      continue;
    }
    const std::size_t bin = grid.Bin(p);
    for (std::size_t at = binStart[bin]; at < binStart[bin + 1]; ++at)
    {
      const int r = binRanks[at];
      if (InBox(&allBounds[6 * static_cast<std::size_t>(r)], p))
      {
        routed[r].push_back(i);
        Append(outgoing[r], p, 3);
      }
    }
  }
  for (int r = 0; r < ranks; ++r)
  {
    this->LastNumberOfRoutedPoints += static_cast<vtkIdType>(routed[r].size());
  }
  exchangeSeconds += Since(routeStart);
  routeStart = Clock::now();
  ExchangeBuffers(
    controller, QueryTag, outgoing, incoming, this->LastBytesSent, this->LastBytesReceived);
  exchangeSeconds += Since(routeStart);
  this->UpdateProgress(0.3);

  // 3. Locate and interpolate the points this rank received, in its piece.
  std::vector<vtkIdType> receivedOffsets(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r)
  {
    receivedOffsets[r + 1] =
      receivedOffsets[r] + static_cast<vtkIdType>(incoming[r].size() / (3 * sizeof(double)));
  }
  const vtkIdType received = receivedOffsets[ranks];
  this->LastNumberOfReceivedPoints = received;
  problem.clear();
  vtkPointData* answers = nullptr;
  vtkIdTypeArray* localCells = nullptr;
  std::vector<vtkDataArray*> answeredArrays;
  if (!emptyPiece)
  {
    vtkNew<vtkDoubleArray> coordinates;
    coordinates->SetNumberOfComponents(3);
    coordinates->SetNumberOfTuples(received);
    for (int r = 0; r < ranks; ++r)
    {
      if (!incoming[r].empty())
      {
        std::memcpy(
          coordinates->GetPointer(3 * receivedOffsets[r]), incoming[r].data(), incoming[r].size());
      }
    }
    vtkNew<vtkPoints> points;
    points->SetData(coordinates);
    vtkNew<vtkPolyData> queries;
    queries->SetPoints(points);
    vtkMatrixTreeProbeFilter* local = in.Local;
    local->SetLocatorPrototype(this->LocatorPrototype);
    local->OutputCellIdsOn();
    local->SetProbeArrays(this->ProbeArrays);
    local->SetOutputParametricCoordinates(this->OutputParametricCoordinates);
    local->SetInputData(queries);
    local->SetSourceData(in.Sorted);
    local->Update();
    answers = local->GetOutput() ? local->GetOutput()->GetPointData() : nullptr;
    localCells = answers ? vtkIdTypeArray::SafeDownCast(answers->GetArray("vtkCellId")) : nullptr;
    if (local->GetErrorCode() != vtkErrorCode::NoError || !localCells ||
      localCells->GetNumberOfTuples() != received)
    {
      problem = "no matrix tree could be built on its piece (the locator's error is printed on "
                "that rank)";
    }
    for (std::size_t a = 0; a < probed.size() && problem.empty(); ++a)
    {
      answeredArrays.push_back(answers->GetArray(probed[a].Name.c_str()));
      if (!answeredArrays.back() ||
        answeredArrays.back()->GetNumberOfComponents() != probed[a].Components ||
        answeredArrays.back()->GetDataType() != probed[a].Type)
      {
        problem = "the probe of its piece has no array \"" + probed[a].Name + "\" as expected";
      }
    }
    this->NumberOfLocatorBuilds = local->GetNumberOfLocatorBuilds();
    this->LastBuildSeconds = local->GetLastBuildSeconds();
    this->LastLocateSeconds = local->GetLastLocateSeconds();
    this->LastInterpolateSeconds = local->GetLastInterpolateSeconds();
    this->SetLastBackendUsed(local->GetLastBackendUsed());
  }
  else
  {
    this->LastBuildSeconds = this->LastLocateSeconds = this->LastInterpolateSeconds = 0.0;
    this->SetLastBackendUsed("none");
  }
  auto agreeStart = Clock::now();
  verdicts = AllGatherStrings(controller, problem.empty() ? std::string() : 'E' + problem,
    this->LastBytesSent, this->LastBytesReceived);
  for (int r = 0; r < ranks; ++r)
  {
    if (!verdicts[r].empty())
    {
      errors << (errors.tellp() > 0 ? "; " : "") << "rank " << r << ": " << verdicts[r].substr(1);
    }
  }
  if (errors.tellp() > 0)
  {
    vtkErrorMacro("Cannot probe on rank " << me << " of " << ranks << ": " << errors.str());
    this->SetErrorCode(vtkErrorCode::UserError);
    return 0;
  }
  exchangeSeconds += Since(agreeStart);
  this->UpdateProgress(0.7);

  // 4. Answer: per asking rank, the global cell id of each of its points (-1: not here), then
  // each probed array's tuples of the points found, as raw bytes of the array's own type.
  outgoing.assign(ranks, {});
  if (!emptyPiece)
  {
    for (int r = 0; r < ranks; ++r)
    {
      const vtkIdType begin = receivedOffsets[r], end = receivedOffsets[r + 1];
      std::vector<long long> ids(end - begin);
      vtkNew<vtkIdList> found;
      for (vtkIdType q = begin; q < end; ++q)
      {
        const vtkIdType cell = localCells->GetValue(q);
        ids[q - begin] = cell < 0 ? -1 : in.SortedGlobalIds[cell];
        if (cell >= 0)
        {
          found->InsertNextId(q);
        }
      }
      Append(outgoing[r], ids.data(), ids.size());
      vtkNew<vtkIdList> compact;
      compact->SetNumberOfIds(found->GetNumberOfIds());
      std::iota(compact->begin(), compact->end(), 0);
      for (std::size_t a = 0; a < probed.size(); ++a)
      {
        vtkSmartPointer<vtkDataArray> tuples =
          vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(probed[a].Type));
        tuples->SetNumberOfComponents(probed[a].Components);
        tuples->SetNumberOfTuples(found->GetNumberOfIds());
        if (found->GetNumberOfIds() > 0)
        {
          tuples->InsertTuples(compact, found, answeredArrays[a]);
          Append(outgoing[r], static_cast<const char*>(tuples->GetVoidPointer(0)),
            static_cast<std::size_t>(tuples->GetNumberOfValues()) * tuples->GetDataTypeSize());
        }
      }
    }
  }
  routeStart = Clock::now();
  ExchangeBuffers(
    controller, AnswerTag, outgoing, incoming, this->LastBytesSent, this->LastBytesReceived);
  exchangeSeconds += Since(routeStart);
  this->LastExchangeSeconds = exchangeSeconds;

  // The answer of smallest global id per point: which rank gave it, and its tuple there.
  std::vector<long long> bestCell(n, -1);
  std::vector<int> bestRank(n, -1);
  std::vector<vtkIdType> bestTuple(n, -1);
  std::vector<std::vector<vtkSmartPointer<vtkDataArray>>> replies(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    const std::vector<vtkIdType>& asked = routed[r];
    if (asked.empty())
    {
      continue;
    }
    const char* at = incoming[r].data();
    const char* const last = at + incoming[r].size();
    std::vector<long long> ids(asked.size());
    if (ids.size() * sizeof(long long) > incoming[r].size())
    {
      // Cannot happen when every rank runs this code with agreed settings; never read past it.
      vtkErrorMacro("Rank " << r << " answered " << incoming[r].size() << " bytes for "
                            << asked.size() << " points: the answers are dropped.");
      continue;
    }
    std::memcpy(ids.data(), at, ids.size() * sizeof(long long));
    at += ids.size() * sizeof(long long);
    vtkIdType foundCount = 0;
    for (std::size_t q = 0; q < asked.size(); ++q)
    {
      if (ids[q] < 0)
      {
        continue;
      }
      const vtkIdType i = asked[q];
      if (bestCell[i] < 0 || ids[q] < bestCell[i])
      {
        bestCell[i] = ids[q];
        bestRank[i] = r;
        bestTuple[i] = foundCount;
      }
      ++foundCount;
    }
    for (const ArrayLayout& l : probed)
    {
      vtkSmartPointer<vtkDataArray> tuples =
        vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(l.Type));
      tuples->SetNumberOfComponents(l.Components);
      tuples->SetNumberOfTuples(foundCount);
      const std::size_t bytes =
        static_cast<std::size_t>(tuples->GetNumberOfValues()) * tuples->GetDataTypeSize();
      if (bytes > static_cast<std::size_t>(last - at))
      {
        vtkErrorMacro("Rank " << r << "'s answer is short for array \"" << l.Name
                              << "\": its values are left zero.");
        tuples->Fill(0.0);
        at = last;
      }
      else if (bytes)
      {
        std::memcpy(tuples->GetVoidPointer(0), at, bytes);
      }
      at += bytes;
      replies[r].push_back(tuples);
    }
  }

  // The output, as the serial filter writes it: the input's structure, the probed arrays, the
  // mask, and the global cell ids when asked.
  this->CopyInputStructure(input, output);
  vtkPointData* outPD = output->GetPointData();
  // The probed arrays, then the mask, the cell ids and the parametric coordinates (the serial
  // filter's order).
  std::vector<vtkSmartPointer<vtkDataArray>> outputs;
  for (std::size_t a = 0; a < probed.size(); ++a)
  {
    const ArrayLayout& l = probed[a];
    vtkSmartPointer<vtkDataArray> out =
      vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(l.Type));
    out->SetName(l.Name.c_str());
    out->SetNumberOfComponents(l.Components);
    out->SetNumberOfTuples(n);
    out->Fill(0.0);
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (bestRank[i] >= 0)
      {
        out->SetTuple(i, bestTuple[i], replies[bestRank[i]][a]);
      }
    }
    if (a == parametricEntry)
    {
      outputs.push_back(out);
      continue;
    }
    if (outPD->HasArray(l.Name.c_str()))
    {
      outPD->RemoveArray(l.Name.c_str());
    }
    outPD->AddArray(out);
    if (l.Attribute >= 0)
    {
      outPD->SetActiveAttribute(l.Name.c_str(), l.Attribute);
    }
  }
  vtkNew<vtkCharArray> mask;
  mask->SetName(
    this->ValidPointMaskArrayName ? this->ValidPointMaskArrayName : "vtkValidPointMask");
  mask->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    mask->SetValue(i, bestCell[i] >= 0 ? 1 : 0);
    if (bestCell[i] >= 0)
    {
      this->GetValidPoints()->InsertNextValue(i);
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
      cellIds->SetValue(i, static_cast<vtkIdType>(bestCell[i]));
    }
    outPD->AddArray(cellIds);
  }
  for (vtkDataArray* out : outputs)
  {
    outPD->AddArray(out);
  }
  this->UpdateProgress(1.0);
  return 1;
}

vtkIdType vtkMatrixTreePProbeFilter::GetLocatorMemorySize()
{
  return this->Internal->Local->GetLocatorMemorySize();
}

void vtkMatrixTreePProbeFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Controller: " << (this->Controller ? this->Controller->GetClassName() : "(none)")
     << "\n";
  os << indent << "GlobalCellIdArrayName: "
     << (this->GlobalCellIdArrayName ? this->GlobalCellIdArrayName : "(global ids attribute)")
     << "\n";
  os << indent << "RoutingGridResolution: " << this->RoutingGridResolution << "\n";
  os << indent << "LastNumberOfRoutedPoints: " << this->LastNumberOfRoutedPoints << "\n";
  os << indent << "LastBytesSent: " << this->LastBytesSent << "\n";
}
