/**
 * @file mtBenchRender.h
 * @brief The rendering section of the benchmark report: frame times and image errors of the
 *        ray-cast mappers against VTK's OpenGL mapper (llvmpipe here), Embree 3 primary rays,
 *        and VTK's unstructured volume mappers, in one run.
 */
#ifndef mtBenchRender_h
#define mtBenchRender_h

#include <ostream>
#include <string>

struct mtBenchOptions;

/** Appends the "Rendering" section (Markdown) to `md`; progress to `log`. Returns false when no
 * X display is available (the section then says so). */
bool mtRenderBenchmarks(const mtBenchOptions& options, std::ostream& log, std::ostream& md);

#endif
