/**
 * @file mtTestSupport.h
 * @brief Small helpers shared by the GoogleTest suites.
 */
#ifndef mtTestSupport_h
#define mtTestSupport_h

#include "vtkCommand.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>

namespace mt
{
namespace test
{
/** Where tests write their files (build tree: Testing/Temporary). */
std::string OutputDirectory();

/** The committed image baselines (source tree: Testing/Baselines). */
std::string BaselineDirectory();

/**
 * Records the error and warning events of the VTK objects it watches, so tests can assert that
 * bad input gave an error (and what it said) instead of a crash or silence.
 */
class ErrorRecorder : public vtkCommand
{
public:
  static ErrorRecorder* New() { return new ErrorRecorder; }
  void Execute(vtkObject*, unsigned long event, void* data) override;

  /** Watch `object`'s ErrorEvent and WarningEvent. */
  void Watch(vtkObject* object);

  int GetNumberOfErrors() const { return this->Errors; }
  int GetNumberOfWarnings() const { return this->Warnings; }
  const std::string& GetLastError() const { return this->LastError; }
  const std::string& GetLastWarning() const { return this->LastWarning; }
  void Clear();

private:
  int Errors = 0;
  int Warnings = 0;
  std::string LastError;
  std::string LastWarning;
};
} // namespace test
} // namespace mt

#endif
