/**
 * @file mtChildProcessRead.h
 * @brief VTK's readers run in a child process, so that a reader crashing on a malformed file is
 *        an error message and not the end of the command.
 *
 * Fuzzing found VTK 9.1's legacy and OBJ readers crashing within seconds on malformed files
 * (null reads in vtkDataReader::ReadString and vtkOBJReader::RequestData). The child reads the
 * file and sends the mesh back over a pipe: unstructured grids and polydata as their raw arrays
 * (a copy at pipe speed), anything else marshalled by VTK (vtkCommunicator::MarshalDataObject).
 */
#ifndef mtChildProcessRead_h
#define mtChildProcessRead_h

#include "vtkSmartPointer.h"

#include <functional>
#include <string>

class vtkDataSet;

/** Calls `read` in a child process and returns the mesh it returned. `read` reports a failure by
 * throwing mtCliError, which is rethrown here with its message; a crash of the child (or any
 * other way it ends without a mesh) is an mtCliError naming `file` and `readerName`. Where
 * processes cannot be forked, `read` is called here. */
vtkSmartPointer<vtkDataSet> mtReadInChildProcess(
  const std::function<vtkSmartPointer<vtkDataSet>()>& read, const std::string& file,
  const std::string& readerName);

#endif
