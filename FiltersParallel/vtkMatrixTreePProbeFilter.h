/**
 * @class   vtkMatrixTreePProbeFilter
 * @brief   Distributed probing and point location: every rank holds a piece of a tetrahedral
 *          mesh and its own matrix tree; probe points go only to the ranks whose pieces can
 *          hold them, and the answers come back in the input's order.
 *
 * Input (port 0, on every rank): the points to probe, any number on any rank (none is fine).
 * Source (port 1, on every rank): this rank's piece, a vtkUnstructuredGrid of linear volume cells (tetrahedra, pyramids, wedges, hexahedra, voxels)
 * (an empty piece is fine), whose cells carry a global cell id: the cell data's global ids
 * (vtkDataSetAttributes::GetGlobalIds, as vtkGenerateGlobalIds or vtkPDistributedDataFilter
 * give), or the integer array named by GlobalCellIdArrayName. On one rank the local ids serve.
 *
 * What it does, per update:
 *  1. Agree: every rank checks its piece (global ids present, unique and integral; the source's
 *     arrays the same on every non-empty piece) and all ranks learn every rank's verdict, so an
 *     error on one rank is an error on all, with the same message, and no rank waits forever.
 *  2. Route: the piece bounds and an occupancy grid of each piece (RoutingGridResolution^3
 *     bits over the union of the pieces' bounds, a bit set where a cell's bounding box
 *     overlaps; 4 kB per rank at 32^3) are gathered once per update. A point is sent to every
 *     rank whose piece bounds contain it and whose bit at the point is set: a conservative
 *     test (the bin index is a monotone function of the coordinate, so a point inside a cell
 *     falls in a bin its cell marked), never a missed piece.
 *  3. Locate and interpolate where the piece is: the rank runs a vtkMatrixTreeProbeFilter on its
 *     piece for all the points it received (one FindCellsForPoints batch, exact: ADAPTIVE
 *     certifies every answer), with its cells sorted by global id, so that among a piece's
 *     cells containing a point the locator's tie rule (smallest id) names the smallest global
 *     id.
 *  4. Answer: for every point it received, the rank sends back the global id of its cell (or
 *     -1), and, for the points found, every probed array's tuple in its own type (bytes copied,
 *     never converted). The asking rank keeps, per point, the answer of smallest global id.
 *
 * So a point on a face or vertex shared by pieces gets the cell of smallest global id, as the
 * serial vtkMatrixTreeProbeFilter on the whole mesh (cells in global id order) gives, and the
 * output is bit for bit the serial one whatever the number of ranks: the mask, every
 * interpolated array, and with OutputCellIds the global cell id in "vtkCellId". Points outside
 * every piece get vtkValidPointMask 0 and zeros, as vtkPProbeFilter gives.
 *
 * The messages go through the controller's vtkCommunicator (VTK::ParallelCore): AllGather and
 * AllGatherV for the small agreed tables, and pairwise Send/Receive in a hypercube order (round
 * r pairs rank k with k XOR r; the lower rank sends first), which cannot deadlock and works on
 * any communicator. The controller is the global controller by default (SetController, as
 * VTK's parallel filters). A single process under mpirun with a non-MPI controller (a
 * vtkDummyController, or none) would silently probe only its own piece: that is an error.
 *
 * Distributed batch point location: ProbeArraysOff, OutputCellIdsOn and
 * OutputParametricCoordinatesOn give the global cell id and the parametric coordinates of each
 * point, and only those travel.
 *
 * Bytes per update: 24 per point and rank it is routed to (the query), 8 back per such pair
 * (the cell id), and the probed arrays' tuple sizes back per point found; plus the agreed tables
 * (6 doubles, RoutingGridResolution^3 bits and the array signature per rank). GetLastBytesSent
 * and GetLastBytesReceived count this rank's share.
 *
 * Progress: 0.1 agreed, 0.3 routed, 0.7 located, 1 assembled. Settings of the serial filter
 * (pass arrays, OutputCellIds, mask name, locator prototype) apply as they do there; a
 * composite source is not accepted here (a piece is one grid).
 *
 * @sa vtkMatrixTreeProbeFilter vtkPProbeFilter vtkPDistributedDataFilter
 */
#ifndef vtkMatrixTreePProbeFilter_h
#define vtkMatrixTreePProbeFilter_h

#include "vtkMatrixTreeFiltersParallelModule.h" // export
#include "vtkMatrixTreeProbeFilter.h"

#include <memory>

class vtkMultiProcessController;

class VTKMATRIXTREEFILTERSPARALLEL_EXPORT vtkMatrixTreePProbeFilter
  : public vtkMatrixTreeProbeFilter
{
public:
  static vtkMatrixTreePProbeFilter* New();
  vtkTypeMacro(vtkMatrixTreePProbeFilter, vtkMatrixTreeProbeFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The controller whose processes hold the pieces (default: the global controller). With
   * none, or one process, the filter probes its one piece. */
  virtual void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  ///@{
  /** The integer cell array of global cell ids. Unset (the default): the cell data's global ids
   * attribute. */
  vtkSetStringMacro(GlobalCellIdArrayName);
  vtkGetStringMacro(GlobalCellIdArrayName);
  ///@}

  ///@{
  /** Bins per axis of the routing grid (default 32, 2 to 256): finer routes fewer points to
   * pieces that cannot hold them, and gathers RoutingGridResolution^3 / 8 bytes per rank. */
  vtkSetClampMacro(RoutingGridResolution, int, 2, 256);
  vtkGetMacro(RoutingGridResolution, int);
  ///@}

  ///@{
  /** Figures of the last update on this rank: the (point, rank) pairs this rank's points were
   * routed to (a point in no piece counts 0, on a piece boundary possibly 2 or more), the points
   * it located for all ranks, bytes it sent and received (queries, answers and the agreed
   * tables), and seconds spent exchanging (waits included). */
  vtkIdType GetLastNumberOfRoutedPoints() const { return this->LastNumberOfRoutedPoints; }
  vtkIdType GetLastNumberOfReceivedPoints() const { return this->LastNumberOfReceivedPoints; }
  vtkIdType GetLastBytesSent() const { return this->LastBytesSent; }
  vtkIdType GetLastBytesReceived() const { return this->LastBytesReceived; }
  double GetLastExchangeSeconds() const { return this->LastExchangeSeconds; }
  ///@}

  /** Bytes of this rank's locator: the tree and geometry of its piece only. */
  vtkIdType GetLocatorMemorySize() override;

protected:
  vtkMatrixTreePProbeFilter();
  ~vtkMatrixTreePProbeFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void GetSourcePiece(int& piece, int& pieces) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkMultiProcessController* Controller = nullptr;
  char* GlobalCellIdArrayName = nullptr;
  int RoutingGridResolution = 32;

  vtkIdType LastNumberOfRoutedPoints = 0;
  vtkIdType LastNumberOfReceivedPoints = 0;
  vtkIdType LastBytesSent = 0;
  vtkIdType LastBytesReceived = 0;
  double LastExchangeSeconds = 0.0;

private:
  vtkMatrixTreePProbeFilter(const vtkMatrixTreePProbeFilter&) = delete;
  void operator=(const vtkMatrixTreePProbeFilter&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
