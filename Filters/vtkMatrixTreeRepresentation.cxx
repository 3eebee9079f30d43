#include "vtkMatrixTreeRepresentation.h"

#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkMatrixTreeRepresentation);

vtkMatrixTreeRepresentation::vtkMatrixTreeRepresentation()
  : LocatorPrototype(vtkSmartPointer<vtkMatrixTreeLocator>::New())
  , Locator(vtkMatrixTreeLocator::New())
{
}

//------------------------------------------------------------------------------
void vtkMatrixTreeRepresentation::SetLocatorPrototype(vtkMatrixTreeLocator* prototype)
{
  if (prototype && prototype == this->LocatorPrototype)
  {
    return;
  }
  this->LocatorPrototype =
    prototype ? prototype : vtkSmartPointer<vtkMatrixTreeLocator>::New().GetPointer();
  this->Modified();
}

vtkMatrixTreeLocator* vtkMatrixTreeRepresentation::GetLocatorPrototype()
{
  return this->LocatorPrototype;
}

vtkMTimeType vtkMatrixTreeRepresentation::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->LocatorPrototype->GetMTime());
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
  this->Locator->CopySettings(this->LocatorPrototype);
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
  os << indent << "LocatorPrototype: " << this->LocatorPrototype->GetTreeTypeAsString()
     << ", leaf budget " << this->LocatorPrototype->GetLeafBudget() << ", max height "
     << this->LocatorPrototype->GetMaxHeight() << "\n";
}
