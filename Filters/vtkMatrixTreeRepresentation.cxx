#include "vtkMatrixTreeRepresentation.h"

#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkMatrixTreeRepresentation);

vtkMatrixTreeRepresentation::vtkMatrixTreeRepresentation()
  : Locator(vtkMatrixTreeLocator::New())
{
}

vtkMatrixTreeRepresentation::~vtkMatrixTreeRepresentation()
{
  this->Locator->Delete();
}

vtkMatrixTreeLocator* vtkMatrixTreeRepresentation::GetLocator()
{
  return this->Locator;
}

int vtkMatrixTreeRepresentation::GetTreeHeight()
{
  return this->Locator->GetTreeHeight();
}

int vtkMatrixTreeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkMatrixTreeRepresentation::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!input || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The input has no cells to build a tree on.");
    return 0;
  }
  this->Locator->SetDataSet(input);
  this->Locator->SetTreeType(this->TreeType);
  this->Locator->SetLeafBudget(this->LeafBudget);
  this->Locator->SetMaxHeight(this->MaxHeight);
  this->Locator->BuildLocator();
  if (this->Locator->GetNumberOfNodes() == 0)
  {
    vtkErrorMacro("The locator could not be built on this input (see its error).");
    return 0;
  }
  this->UpdateProgress(0.5);
  if (this->Level > this->Locator->GetTreeHeight())
  {
    vtkWarningMacro("Level " << this->Level << " is below the deepest level of this tree ("
                             << this->Locator->GetTreeHeight() << "): the output is empty.");
  }
  this->Locator->GenerateRepresentation(this->Level, output);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMatrixTreeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Level: " << this->Level << "\n";
  os << indent << "TreeType: " << this->TreeType << "\n";
  os << indent << "LeafBudget: " << this->LeafBudget << "\n";
  os << indent << "MaxHeight: " << this->MaxHeight << "\n";
}
