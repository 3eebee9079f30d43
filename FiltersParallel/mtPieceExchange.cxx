#include "mtPieceExchange.h"

#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkMPI.h"
#include "vtkMultiProcessController.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace mt
{
namespace pieces
{
namespace
{
// One MPI message holds at most INT_MAX elements: longer buffers go in pieces of this size.
constexpr long long MaxMessageBytes = 1LL << 30;

void SendBuffer(vtkCommunicator* comm, const std::vector<char>& buffer, int partner, int tag)
{
  const long long size = static_cast<long long>(buffer.size());
  comm->Send(&size, 1, partner, tag);
  for (long long offset = 0; offset < size; offset += MaxMessageBytes)
  {
    comm->Send(buffer.data() + offset, std::min(MaxMessageBytes, size - offset), partner, tag);
  }
}

void ReceiveBuffer(vtkCommunicator* comm, std::vector<char>& buffer, int partner, int tag)
{
  long long size = 0;
  comm->Receive(&size, 1, partner, tag);
  buffer.resize(static_cast<std::size_t>(size));
  for (long long offset = 0; offset < size; offset += MaxMessageBytes)
  {
    comm->Receive(buffer.data() + offset, std::min(MaxMessageBytes, size - offset), partner, tag);
  }
}
} // namespace

int LaunchedProcesses()
{
  int initialized = 0;
  MPI_Initialized(&initialized);
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (initialized && !finalized)
  {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
  for (const char* variable :
    { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS" })
  {
    if (const char* value = std::getenv(variable))
    {
      const int size = std::atoi(value);
      if (size > 1)
      {
        return size;
      }
    }
  }
  return 1;
}

std::vector<ArrayLayout> ProbedArrays(vtkUnstructuredGrid* piece)
{
  std::vector<ArrayLayout> layouts;
  for (int kind = 0; kind < 2; ++kind)
  {
    vtkDataSetAttributes* attributes = kind == 0
      ? static_cast<vtkDataSetAttributes*>(piece->GetPointData())
      : static_cast<vtkDataSetAttributes*>(piece->GetCellData());
    for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = attributes->GetArray(a);
      if (!array || !array->GetName())
      {
        continue;
      }
      ArrayLayout layout;
      layout.Name = array->GetName();
      layout.Type = array->GetDataType();
      layout.Components = array->GetNumberOfComponents();
      layout.Attribute = kind == 0 ? attributes->IsArrayAnAttribute(a) : -1;
      layouts.erase(std::remove_if(layouts.begin(), layouts.end(),
                      [&](const ArrayLayout& l) { return l.Name == layout.Name; }),
        layouts.end());
      layouts.push_back(layout);
    }
  }
  return layouts;
}

std::string EncodeLayouts(const std::vector<ArrayLayout>& layouts)
{
  std::ostringstream s;
  for (const ArrayLayout& l : layouts)
  {
    s << l.Name.size() << ':' << l.Name << ':' << l.Type << ':' << l.Components << ':'
      << l.Attribute << ';';
  }
  return s.str();
}

std::vector<ArrayLayout> DecodeLayouts(const std::string& text)
{
  std::vector<ArrayLayout> layouts;
  std::istringstream s(text);
  std::size_t length;
  char colon;
  while (s >> length >> colon)
  {
    ArrayLayout l;
    l.Name.resize(length);
    s.read(&l.Name[0], static_cast<std::streamsize>(length));
    char separator;
    s >> colon >> l.Type >> colon >> l.Components >> colon >> l.Attribute >> separator;
    layouts.push_back(l);
  }
  return layouts;
}

std::string DescribeLayouts(const std::vector<ArrayLayout>& layouts)
{
  if (layouts.empty())
  {
    return "no arrays";
  }
  std::ostringstream s;
  for (std::size_t i = 0; i < layouts.size(); ++i)
  {
    s << (i ? ", " : "") << '"' << layouts[i].Name << "\" ("
      << vtkImageScalarTypeNameMacro(layouts[i].Type) << " x" << layouts[i].Components << ')';
  }
  return s.str();
}

std::vector<std::string> AllGatherStrings(vtkMultiProcessController* controller,
  const std::string& mine, vtkIdType& bytesSent, vtkIdType& bytesReceived)
{
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  if (ranks == 1)
  {
    return { mine };
  }
  vtkCommunicator* comm = controller->GetCommunicator();
  const long long length = static_cast<long long>(mine.size());
  std::vector<long long> lengths(ranks);
  comm->AllGather(&length, lengths.data(), 1);
  std::vector<vtkIdType> counts(ranks), offsets(ranks);
  vtkIdType total = 0;
  for (int r = 0; r < ranks; ++r)
  {
    counts[r] = static_cast<vtkIdType>(lengths[r]);
    offsets[r] = total;
    total += counts[r];
  }
  std::vector<char> all(std::max<vtkIdType>(total, 1));
  comm->AllGatherV(
    mine.data(), all.data(), static_cast<vtkIdType>(mine.size()), counts.data(), offsets.data());
  bytesSent += static_cast<vtkIdType>(sizeof(long long) + mine.size()) * (ranks - 1);
  bytesReceived += static_cast<vtkIdType>(sizeof(long long) * (ranks - 1) + total - mine.size());
  std::vector<std::string> strings(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    strings[r].assign(all.data() + offsets[r], static_cast<std::size_t>(counts[r]));
  }
  return strings;
}

void ExchangeBuffers(vtkMultiProcessController* controller, int tag,
  std::vector<std::vector<char>>& outgoing, std::vector<std::vector<char>>& incoming,
  vtkIdType& bytesSent, vtkIdType& bytesReceived)
{
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int me = controller ? controller->GetLocalProcessId() : 0;
  incoming.assign(ranks, {});
  incoming[me].swap(outgoing[me]);
  int rounds = 1;
  while (rounds < ranks)
  {
    rounds <<= 1;
  }
  for (int k = 1; k < rounds; ++k)
  {
    const int partner = me ^ k;
    if (partner >= ranks)
    {
      continue;
    }
    vtkCommunicator* comm = controller->GetCommunicator();
    if (me < partner)
    {
      SendBuffer(comm, outgoing[partner], partner, tag);
      ReceiveBuffer(comm, incoming[partner], partner, tag);
    }
    else
    {
      ReceiveBuffer(comm, incoming[partner], partner, tag);
      SendBuffer(comm, outgoing[partner], partner, tag);
    }
    bytesSent += static_cast<vtkIdType>(sizeof(long long) + outgoing[partner].size());
    bytesReceived += static_cast<vtkIdType>(sizeof(long long) + incoming[partner].size());
  }
}

} // namespace pieces
} // namespace mt
