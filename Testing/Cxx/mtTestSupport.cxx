#include "mtTestSupport.h"

namespace mt
{
namespace test
{
std::string OutputDirectory()
{
  return MATRIXTREE_TEST_OUTPUT_DIR;
}

std::string BaselineDirectory()
{
  return MATRIXTREE_BASELINE_DIR;
}

void ErrorRecorder::Execute(vtkObject*, unsigned long event, void* data)
{
  const char* text = static_cast<const char*>(data);
  if (event == vtkCommand::ErrorEvent)
  {
    ++this->Errors;
    this->LastError = text ? text : "";
  }
  else if (event == vtkCommand::WarningEvent)
  {
    ++this->Warnings;
    this->LastWarning = text ? text : "";
  }
}

void ErrorRecorder::Watch(vtkObject* object)
{
  object->AddObserver(vtkCommand::ErrorEvent, this);
  object->AddObserver(vtkCommand::WarningEvent, this);
}

void ErrorRecorder::Clear()
{
  this->Errors = 0;
  this->Warnings = 0;
  this->LastError.clear();
  this->LastWarning.clear();
}
} // namespace test
} // namespace mt
