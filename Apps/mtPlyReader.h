/**
 * @file mtPlyReader.h
 * @brief The CLI's .ply reader.
 */
#ifndef mtPlyReader_h
#define mtPlyReader_h

#include <string>

class vtkPolyData;

/// Reads a .ply file (ascii, binary little or big endian) into `surface`: the vertices' x, y, z
/// and the faces' vertex lists; other properties and elements are read past. Returns what is
/// wrong with the file, or an empty string. Our own reader, walking the whole body as the header
/// describes it and checking every index: vtkPLYReader trusts the header and the indices, and
/// crashed on truncated files, indices out of range and a dozen more malformed headers and
/// bodies that fuzzing found (Testing/Fuzz).
std::string mtReadPly(const std::string& file, vtkPolyData* surface);

#endif
