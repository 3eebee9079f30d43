/**
 * @file mtPieceExchange.h
 * @brief What the ranks of vtkMatrixTreePProbeFilter tell each other: every rank's string to
 *        every rank, byte buffers exchanged pairwise, and the probed arrays' layout as text.
 *
 * Only vtkCommunicator is used (VTK 9.1 has no all-to-all); every function that talks is
 * collective: each rank of the controller must call it.
 */
#ifndef mtPieceExchange_h
#define mtPieceExchange_h

#include "vtkType.h"

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

class vtkMultiProcessController;
class vtkUnstructuredGrid;

namespace mt
{
namespace pieces
{
// Message tags of the two pairwise exchanges.
constexpr int QueryTag = 73101;
constexpr int AnswerTag = 73102;

// The processes of MPI_COMM_WORLD as the launcher or MPI sees them (1 when not launched by an
// MPI launcher): a one-process controller under mpirun -np 4 would probe a quarter of the mesh.
int LaunchedProcesses();

// One probed array as the serial filter writes it: name, type, components, attribute (-1: none).
struct ArrayLayout
{
  std::string Name;
  int Type = VTK_DOUBLE;
  int Components = 1;
  int Attribute = -1;
};

// The arrays the serial filter writes for `piece`, in its order: point arrays (interpolated),
// then cell arrays (copied); a later array replaces an earlier one of the same name and moves to
// the end, as vtkPointData::RemoveArray + AddArray do there.
std::vector<ArrayLayout> ProbedArrays(vtkUnstructuredGrid* piece);

// "name:type:components:attribute;" per array, the name's length first (names may hold ':').
std::string EncodeLayouts(const std::vector<ArrayLayout>& layouts);
std::vector<ArrayLayout> DecodeLayouts(const std::string& text);
// A readable list of layouts for error messages.
std::string DescribeLayouts(const std::vector<ArrayLayout>& layouts);

// Every rank's string, in rank order (collective: every rank must call it).
std::vector<std::string> AllGatherStrings(vtkMultiProcessController* controller,
  const std::string& mine, vtkIdType& bytesSent, vtkIdType& bytesReceived);

// outgoing[r] goes to rank r, incoming[r] comes from rank r (this rank's own moves across).
// Round k pairs rank q with q XOR k: each round is a perfect matching of the ranks that have a
// partner, the lower rank sends first, so blocking sends cannot deadlock (collective).
void ExchangeBuffers(vtkMultiProcessController* controller, int tag,
  std::vector<std::vector<char>>& outgoing, std::vector<std::vector<char>>& incoming,
  vtkIdType& bytesSent, vtkIdType& bytesReceived);

/** `count` values appended to `buffer` as their bytes. */
template <typename T>
void Append(std::vector<char>& buffer, const T* values, std::size_t count)
{
  const std::size_t at = buffer.size();
  buffer.resize(at + count * sizeof(T));
  if (count)
  {
    std::memcpy(buffer.data() + at, values, count * sizeof(T));
  }
}

} // namespace pieces
} // namespace mt

#endif
