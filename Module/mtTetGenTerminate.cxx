// TetGen 1.5.0 reports every failure through terminatetetgen(mesh, code), an inline function of
// tetgen.h that libtet exports as a weak symbol. Built as a library (TETLIBRARY) it frees the
// mesh's memory and throws the code; tetrahedralize() then unwinds through the destructor of its
// local tetgenmesh, which frees the same memory again: a double free, so a self-intersecting
// surface crashes the process instead of raising an error (seen here: SIGSEGV in
// tetgenmesh::memorypool::~memorypool).
//
// This strong definition takes precedence over libtet's weak one for libtet's own calls (ELF
// symbol interposition), provided it is in the lookup scope when libtet's references are bound.
// It lives in MatrixTree::Core, the first of our libraries that needs libtet: an executable has
// it in its global scope, and Python's RTLD_LOCAL import of the Core module binds libtet in the
// scope [Core's module, libvtkMatrixTreeCore, ..., libtet]. Defined in MatrixTree::Filters, as it
// was, Python had loaded and bound libtet with Core before Filters came: the double free crashed
// vtkTetGenMesher from Python (test_matrixtree.py checks it no longer does).
// It only throws; the destructor frees the memory once. TestTetGenMesher checks the result: every
// TetGen error case ends in a VTK error, not a crash.
//
// tetgen.h is deliberately not included here: it defines the inline version.
class tetgenmesh;

void terminatetetgen(tetgenmesh*, int code)
{
  throw code;
}
