#include "mtPlyReader.h"

#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

std::string mtReadPly(const std::string& file, vtkPolyData* surface)
{
  std::ifstream in(file, std::ios::binary);
  std::string line, format;
  if (!std::getline(in, line) || line.compare(0, 3, "ply") != 0)
  {
    return "not a PLY file (no 'ply' line)";
  }
  struct Property
  {
    std::string Name;
    int Size = 0, CountSize = 0; // CountSize > 0: a list whose count has that many bytes
    bool Float = false, Signed = false;
  };
  struct Element
  {
    std::string Name;
    std::uint64_t Count = 0;
    std::vector<Property> Properties;
  };
  static const std::map<std::string, std::pair<int, int>> types = { { "char", { 1, 1 } },
    { "int8", { 1, 1 } }, { "uchar", { 1, 0 } }, { "uint8", { 1, 0 } }, { "short", { 2, 1 } },
    { "int16", { 2, 1 } }, { "ushort", { 2, 0 } }, { "uint16", { 2, 0 } }, { "int", { 4, 1 } },
    { "int32", { 4, 1 } }, { "uint", { 4, 0 } }, { "uint32", { 4, 0 } }, { "float", { 4, 2 } },
    { "float32", { 4, 2 } }, { "double", { 8, 2 } }, { "float64", { 8, 2 } } };
  auto type = [&](const std::string& name, Property& p, bool count)
  {
    const auto t = types.find(name);
    if (t == types.end())
    {
      return false;
    }
    (count ? p.CountSize : p.Size) = t->second.first;
    if (!count)
    {
      p.Float = t->second.second == 2;
      p.Signed = t->second.second == 1;
    }
    return true;
  };
  std::vector<Element> elements;
  while (std::getline(in, line))
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (std::any_of(line.begin(), line.end(),
          [](char c) { return (c < 32 && c != '\t') || static_cast<unsigned char>(c) > 126; }))
    {
      return "its header holds bytes that are not text";
    }
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header")
    {
      break;
    }
    if (word == "format")
    {
      if (!format.empty())
      {
        return "its header has two format lines";
      }
      words >> format;
    }
    else if (word == "element")
    {
      Element e;
      std::string count, extra;
      if (!(words >> e.Name >> count) || (words >> extra) || count.empty() || count.size() > 18 ||
        !std::all_of(count.begin(), count.end(), [](char c) { return c >= '0' && c <= '9'; }))
      {
        return "bad header line '" + line + "'";
      }
      e.Count = std::stoull(count);
      if (std::any_of(
            elements.begin(), elements.end(), [&](const Element& o) { return o.Name == e.Name; }))
      {
        return "its header has two elements named " + e.Name;
      }
      elements.push_back(e);
    }
    else if (word == "property")
    {
      Property p;
      std::string t, c;
      words >> t;
      bool ok = !elements.empty();
      if (t == "list")
      {
        words >> c >> t;
        ok = ok && type(c, p, true) && !p.Float;
      }
      std::string extra;
      ok = ok && type(t, p, false) && static_cast<bool>(words >> p.Name) && !(words >> extra);
      if (!ok)
      {
        return "bad header line '" + line + "'";
      }
      elements.back().Properties.push_back(p);
    }
    else if (word != "comment" && word != "obj_info") // a blank line too
    {
      return "bad header line '" + line + "'";
    }
  }
  if (!in)
  {
    return "the header has no end_header line";
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
  {
    return "unknown format '" + format + "'";
  }
  // Vertices with x, y, z; faces with their vertex list.
  if (std::none_of(
        elements.begin(), elements.end(), [](const Element& e) { return e.Name == "vertex"; }))
  {
    return "it has no vertex element";
  }
  for (const Element& e : elements)
  {
    auto has = [&](const char* name, bool list)
    {
      return std::any_of(e.Properties.begin(), e.Properties.end(),
        [&](const Property& p) { return p.Name == name && (p.CountSize > 0) == list; });
    };
    if (e.Properties.empty())
    {
      return "element " + e.Name + " has no properties";
    }
    if (e.Name == "vertex" && !(has("x", false) && has("y", false) && has("z", false)))
    {
      return "its vertices lack an x, y or z property";
    }
    if (e.Name == "face" && !has("vertex_indices", true) && !has("vertex_index", true))
    {
      return "its faces have no vertex_indices list";
    }
  }
  const bool ascii = format == "ascii";
  const bool swap = format == "binary_big_endian";
  std::uint64_t vertices = 0;
  for (const Element& e : elements)
  {
    vertices = e.Name == "vertex" ? e.Count : vertices;
  }
  // One value of a property: as a double (ascii, or binary in the file's byte order).
  // An ascii element is one line: its values come from that line only.
  std::istringstream words;
  auto read = [&](int size, bool isFloat, bool isSigned, double& value)
  {
    if (ascii)
    {
      return static_cast<bool>(words >> value);
    }
    unsigned char b[8];
    if (!in.read(reinterpret_cast<char*>(b), size))
    {
      return false;
    }
    if (swap)
    {
      std::reverse(b, b + size);
    }
    std::uint64_t u = 0;
    std::memcpy(&u, b, size); // little-endian host (x86-64, arm64)
    if (isFloat)
    {
      float f;
      double d;
      size == 4 ? (std::memcpy(&f, b, 4), value = f) : (std::memcpy(&d, b, 8), value = d);
    }
    else if (isSigned)
    {
      const int shift = 64 - 8 * size;
      value = static_cast<double>(static_cast<std::int64_t>(u << shift) >> shift);
    }
    else
    {
      value = static_cast<double>(u);
    }
    return true;
  };
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> faces;
  std::vector<vtkIdType> face;
  for (const Element& e : elements)
  {
    const bool isVertex = e.Name == "vertex", isFace = e.Name == "face";
    for (std::uint64_t i = 0; i < e.Count; ++i)
    {
      double xyz[3] = { 0.0, 0.0, 0.0 };
      face.clear();
      if (ascii)
      {
        std::string elementLine;
        // A whole line of plain text, with its end of line.
        if (!std::getline(in, elementLine) || in.eof() ||
          std::any_of(elementLine.begin(), elementLine.end(),
            [](char c)
            { return (c < 32 && c != '\t' && c != '\r') || static_cast<unsigned char>(c) > 126; }))
        {
          return e.Name + " " + std::to_string(i) +
            (ascii ? " is cut short (too few values on its line)"
                   : " is cut short (the file ends inside it)");
        }
        words.clear();
        words.str(elementLine);
      }
      for (const Property& p : e.Properties)
      {
        double value = 0.0;
        std::uint64_t n = 1;
        if (p.CountSize > 0)
        {
          if (!read(p.CountSize, false, false, value) || value < 0)
          {
            return e.Name + " " + std::to_string(i) +
              (ascii ? " is cut short (too few values on its line)"
                     : " is cut short (the file ends inside it)");
          }
          // A count its type can hold (ascii: any number was read), and whole.
          if (value != std::floor(value) || value > std::ldexp(1.0, 8 * p.CountSize) - 1.0)
          {
            std::ostringstream os;
            os << e.Name << " " << i << " has a list of " << value << " values";
            return os.str();
          }
          n = static_cast<std::uint64_t>(value);
        }
        const bool indices =
          p.CountSize > 0 && (p.Name == "vertex_indices" || p.Name == "vertex_index");
        for (std::uint64_t k = 0; k < n; ++k)
        {
          if (!read(p.Size, p.Float, p.Signed, value))
          {
            return e.Name + " " + std::to_string(i) +
              (ascii ? " is cut short (too few values on its line)"
                     : " is cut short (the file ends inside it)");
          }
          if (indices && (value < 0 || value >= static_cast<double>(vertices)))
          {
            std::ostringstream os;
            os << e.Name << " " << i << " names vertex " << value << ", but there are " << vertices
               << " vertices";
            return os.str();
          }
          if (isFace && indices)
          {
            face.push_back(static_cast<vtkIdType>(value));
          }
          else if (isVertex && p.CountSize == 0 && p.Name.size() == 1 && p.Name[0] >= 'x' &&
            p.Name[0] <= 'z')
          {
            xyz[p.Name[0] - 'x'] = value;
          }
        }
      }
      if (isVertex)
      {
        points->InsertNextPoint(xyz);
      }
      else if (isFace)
      {
        faces->InsertNextCell(static_cast<vtkIdType>(face.size()), face.data());
      }
    }
  }
  surface->SetPoints(points);
  surface->SetPolys(faces);
  return std::string();
}
