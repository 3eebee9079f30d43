/**
 * @class   vtkMatrixTreeRepresentation
 * @brief   The boxes of a matrix tree's nodes, for looking at the structure.
 *
 * Input: the dataset a vtkMatrixTreeLocator is built on (tetrahedra or triangles). Output:
 * polydata with six quads per node box, for the nodes of one Level (leaves and inner nodes) or,
 * with Level = -1 (default), for all leaves; cell data "PrimitiveCount" (the primitive
 * references in the node's leaves: a leaf's own, an inner node's summed over its subtree; the
 * active scalars), "Level" and "IsLeaf". The tree settings are the locator's; GetLocator gives
 * the locator built, which later queries may use.
 */
#ifndef vtkMatrixTreeRepresentation_h
#define vtkMatrixTreeRepresentation_h

#include "vtkMatrixTreeFiltersModule.h" // export
#include "vtkPolyDataAlgorithm.h"
#include "vtkSmartPointer.h" // for LocatorPrototype

class vtkMatrixTreeLocator;

class VTKMATRIXTREEFILTERS_EXPORT vtkMatrixTreeRepresentation : public vtkPolyDataAlgorithm
{
public:
  static vtkMatrixTreeRepresentation* New();
  vtkTypeMacro(vtkMatrixTreeRepresentation, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The level to show (0 = the root cells), or -1 (default) for all leaves. */
  vtkSetClampMacro(Level, int, -1, 48);
  vtkGetMacro(Level, int);
  ///@}

  ///@{
  /** The settings of the locator it shows builds (tree type, precision, backend, leaf budget, height,
   * chunk size; vtkMatrixTreeLocator::CopySettings): a prototype whose settings are copied, as
   * vtkProbeFilter takes a cell locator prototype. Never null: a default locator to begin with,
   * and setting null restores one. Changing the prototype's settings is a change of this filter
   * (GetMTime). */
  void SetLocatorPrototype(vtkMatrixTreeLocator* prototype);
  vtkMatrixTreeLocator* GetLocatorPrototype();
  vtkMTimeType GetMTime() override;
  ///@}

  /** The locator built on the last input. */
  vtkMatrixTreeLocator* GetLocator();

  /** The height of the last tree built (levels below the root). */
  int GetTreeHeight();

protected:
  vtkMatrixTreeRepresentation();
  ~vtkMatrixTreeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Level = -1;
  vtkSmartPointer<vtkMatrixTreeLocator> LocatorPrototype;
  vtkMatrixTreeLocator* Locator;

private:
  vtkMatrixTreeRepresentation(const vtkMatrixTreeRepresentation&) = delete;
  void operator=(const vtkMatrixTreeRepresentation&) = delete;
};

#endif
