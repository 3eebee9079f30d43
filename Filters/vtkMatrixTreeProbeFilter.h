/**
 * @class   vtkMatrixTreeProbeFilter
 * @brief   Batch probing of tetrahedral meshes through a matrix tree: vtkProbeFilter's job in
 *          one locator query for all points.
 *
 * Input (port 0): the points to probe, any vtkDataSet (its points). Source (port 1): a
 * vtkUnstructuredGrid of linear tetrahedra, or a vtkPartitionedDataSet / vtkMultiBlockDataSet
 * / vtkPartitionedDataSetCollection of them (a point takes the first block that contains it).
 * All points are located in one vtkMatrixTreeLocator::FindCellsForPoints batch per block (with
 * its certified precision: a point in the closure of the mesh is never reported outside), then
 * every point array of the source is interpolated with the tetrahedron's barycentric weights
 * and every cell array is passed as the value of the containing cell. As vtkProbeFilter does,
 * the output has the input's structure, a `vtkValidPointMask` char array (1 where a cell was
 * found; values elsewhere are 0), and, when asked, the input's own point, cell and field arrays.
 *
 * The locators are kept between updates and rebuilt only when a source block changed: moving
 * or replacing the probe points reuses them (GetNumberOfLocatorBuilds counts the builds).
 * Progress is reported and AbortExecute is honoured between blocks and arrays.
 */
#ifndef vtkMatrixTreeProbeFilter_h
#define vtkMatrixTreeProbeFilter_h

#include "vtkDataSetAlgorithm.h"
#include "vtkMatrixTreeFiltersModule.h" // export
#include "vtkSmartPointer.h"            // for LocatorPrototype

#include <memory>

class vtkIdTypeArray;
class vtkMatrixTreeLocator;

class VTKMATRIXTREEFILTERS_EXPORT vtkMatrixTreeProbeFilter : public vtkDataSetAlgorithm
{
public:
  static vtkMatrixTreeProbeFilter* New();
  vtkTypeMacro(vtkMatrixTreeProbeFilter, vtkDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The mesh to probe (port 1). */
  void SetSourceData(vtkDataObject* source);
  vtkDataObject* GetSource();
  void SetSourceConnection(vtkAlgorithmOutput* algOutput);
  ///@}

  ///@{
  /** Keep the input's point, cell and field arrays in the output (off by default, as
   * vtkProbeFilter). A probed array replaces an input point array of the same name. */
  vtkSetMacro(PassPointArrays, bool);
  vtkGetMacro(PassPointArrays, bool);
  vtkBooleanMacro(PassPointArrays, bool);
  vtkSetMacro(PassCellArrays, bool);
  vtkGetMacro(PassCellArrays, bool);
  vtkBooleanMacro(PassCellArrays, bool);
  vtkSetMacro(PassFieldArrays, bool);
  vtkGetMacro(PassFieldArrays, bool);
  vtkBooleanMacro(PassFieldArrays, bool);
  ///@}

  ///@{
  /** Also write the id of the containing cell as the point array "vtkCellId" (-1 outside; for a
   * composite source, the cell's id in its block, and "vtkBlockId" the block's index). Off by
   * default. */
  vtkSetMacro(OutputCellIds, bool);
  vtkGetMacro(OutputCellIds, bool);
  vtkBooleanMacro(OutputCellIds, bool);
  ///@}

  ///@{
  /** Interpolate the source's arrays (on by default). Off, with OutputCellIds on, the filter is
   * batch point location only: the mask, the cell ids, and with OutputParametricCoordinates the
   * parametric coordinates. */
  vtkSetMacro(ProbeArrays, bool);
  vtkGetMacro(ProbeArrays, bool);
  vtkBooleanMacro(ProbeArrays, bool);
  ///@}

  ///@{
  /** Also write the parametric coordinates (r, s, t) of each point in its cell as the point
   * array "vtkParametricCoordinates" (3 doubles, as FindCellsForPoints gives them; zeros
   * outside). Off by default. */
  vtkSetMacro(OutputParametricCoordinates, bool);
  vtkGetMacro(OutputParametricCoordinates, bool);
  vtkBooleanMacro(OutputParametricCoordinates, bool);
  ///@}

  ///@{
  /** The name of the mask array (default "vtkValidPointMask"). */
  vtkSetStringMacro(ValidPointMaskArrayName);
  vtkGetStringMacro(ValidPointMaskArrayName);
  ///@}

  ///@{
  /** The settings of the locators it builds (tree type, precision, backend, leaf budget, height,
   * chunk size; vtkMatrixTreeLocator::CopySettings): a prototype whose settings are copied, as
   * vtkProbeFilter takes a cell locator prototype. Never null: a default locator to begin with,
   * and setting null restores one. Changing the prototype's settings is a change of this filter
   * (GetMTime). */
  void SetLocatorPrototype(vtkMatrixTreeLocator* prototype);
  vtkMatrixTreeLocator* GetLocatorPrototype();
  vtkMTimeType GetMTime() override;
  ///@}

  /** The ids of the points that found a cell in the last update (as vtkProbeFilter). */
  vtkIdTypeArray* GetValidPoints();

  ///@{
  /** Figures of the last update: locator builds so far, seconds building, locating and
   * interpolating, and the backend that located ("OpenCL" or "host"). */
  int GetNumberOfLocatorBuilds() const { return this->NumberOfLocatorBuilds; }
  double GetLastBuildSeconds() const { return this->LastBuildSeconds; }
  double GetLastLocateSeconds() const { return this->LastLocateSeconds; }
  double GetLastInterpolateSeconds() const { return this->LastInterpolateSeconds; }
  const char* GetLastBackendUsed() const;
  ///@}

  /** Bytes of the locators built for the source: their trees and the geometry they keep
   * (vtkMatrixTreeLocator::GetMemorySize + GetGeometryMemorySize), 0 before the first update. */
  virtual vtkIdType GetLocatorMemorySize();

protected:
  vtkMatrixTreeProbeFilter();
  ~vtkMatrixTreeProbeFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /** The piece of the source to ask for: all of it (0 of 1) here; a distributed subclass asks
   * for its rank's. */
  virtual void GetSourcePiece(int& piece, int& pieces);

  /** The output's structure: the input's, and its point, cell and field arrays as the Pass
   * settings say. */
  void CopyInputStructure(vtkDataSet* input, vtkDataSet* output);

  /** For subclasses that locate elsewhere (vtkMatrixTreePProbeFilter). */
  void SetLastBackendUsed(const char* backend);

  bool PassPointArrays = false;
  bool PassCellArrays = false;
  bool PassFieldArrays = false;
  bool OutputCellIds = false;
  bool ProbeArrays = true;
  bool OutputParametricCoordinates = false;
  char* ValidPointMaskArrayName = nullptr;
  vtkSmartPointer<vtkMatrixTreeLocator> LocatorPrototype;

  int NumberOfLocatorBuilds = 0;
  double LastBuildSeconds = 0.0;
  double LastLocateSeconds = 0.0;
  double LastInterpolateSeconds = 0.0;

private:
  vtkMatrixTreeProbeFilter(const vtkMatrixTreeProbeFilter&) = delete;
  void operator=(const vtkMatrixTreeProbeFilter&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
