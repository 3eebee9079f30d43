/**
 * @file mtCliRender.h
 * @brief The pictures of `matrixtree render` and the demo: a mesh ray cast to PNG by our surface
 *        and volume mappers, and the channel's flow picture.
 */
#ifndef mtCliRender_h
#define mtCliRender_h

#include <string>

class vtkDataSet;
class vtkUnstructuredGrid;

struct mtRenderSettings
{
  std::string Mode = "auto"; // surface, volume, both (files get -surface / -volume)
  std::string Array;
  int Width = 800, Height = 600;
};

/** Whether an X display is set (VTK 9.1 renders offscreen through X). */
bool mtHasDisplay();

/** Writes `file` (or file-surface.png and file-volume.png for mode "both"). Throws mtCliError. */
void mtRender(vtkDataSet* data, const mtRenderSettings& settings, const std::string& file);

/** The channel as a CFD user looks at it: the mid-height plane colored by speed, the cylinder,
 * and streamlines seeded upstream, traced through our locator, all ray traced by our surface
 * mapper. Returns the seconds of the frame. Throws mtCliError. */
double mtRenderFlow(
  vtkUnstructuredGrid* grid, const mtRenderSettings& settings, const std::string& file);

#endif
