// matrixtree-bench — the speed-against-error report (docs/benchmarks.md) against VTK's locators.
//
//   matrixtree-bench [--out DIR] [--quick] [--no-render] [--points N] [--peer-points N] [files...]
//
// A program of its own, not a subcommand of the installed `matrixtree`: it links the tests'
// exact references (Testing/Cxx) and the benchmark library, so it is built with
// MATRIXTREE_BUILD_TESTING and MATRIXTREE_BUILD_BENCHMARKS and never installed. It reads meshes
// with the CLI's readers (the library mtCliSupport). `matrixtree bench` runs it when it sits
// beside `matrixtree` (the build tree's bin/).
//
// Exit code 0 on success, 2 on bad arguments, 1 on failure (with a message on stderr).
#include "mtBenchReport.h"
#include "mtCliSupport.h"

#include "vtksys/SystemTools.hxx"

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char* argv[])
{
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h" || args[0] == "help"))
  {
    std::cout << "usage: matrixtree-bench [--out DIR] [--quick] [--no-render] [--points N]\n"
                 "                        [--peer-points N] [--scenes NAME,...] [files...]\n"
                 "  the speed-against-error report against VTK's locators: DIR/benchmarks.md,\n"
                 "  .csv and plots/*.png (default DIR docs); run under xvfb-run -a for the plots;\n"
                 "  --scenes: only the tables of the scenes whose names begin so (\"needles\")\n";
    return 0;
  }
  try
  {
    mtBenchOptions options;
    std::string error;
    if (!mtParseBenchArguments(args, options, error))
    {
      throw mtCliError{ 2, error };
    }
    for (const std::string& file : options.Files)
    {
      options.Meshes.emplace_back(vtksys::SystemTools::GetFilenameName(file), mtReadDataSet(file));
    }
    options.Command = "xvfb-run -a -s \"-screen 0 1280x1024x24\" build/bin/matrixtree-bench";
    for (const std::string& a : args)
    {
      options.Command += " " + a;
    }
    return mtRunBenchmarkReport(options, std::cerr);
  }
  catch (const mtCliError& e)
  {
    std::cerr << "matrixtree-bench: " << e.Message << "\n";
    return e.Code;
  }
}
