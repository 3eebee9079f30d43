// TetGen 1.5.0 reports every failure through terminatetetgen(mesh, code), an inline function of
// tetgen.h that libtet exports as a weak symbol. Built as a library (TETLIBRARY) it frees the
// mesh's memory and throws the code; tetrahedralize() then unwinds through the destructor of its
// local tetgenmesh, which frees the same memory again: a double free, so a self-intersecting
// surface crashes the process instead of raising an error (seen here: SIGSEGV in
// tetgenmesh::memorypool::~memorypool).
//
// This strong definition takes precedence over libtet's weak one for libtet's own calls (ELF
// symbol interposition: our library precedes libtet in the lookup scope of everything that
// loads it). It only throws; the destructor frees the memory once. TestTetGenMesher checks the
// result: every TetGen error case ends in a VTK error, not a crash.
//
// tetgen.h is deliberately not included here: it defines the inline version.
class tetgenmesh;

void terminatetetgen(tetgenmesh*, int code)
{
  throw code;
}
