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
  bool TreeLayer = false; // the flow picture: the tree's leaves cut by the mid-plane on top
};

/** Whether an X display is set (VTK 9.1 renders offscreen through X). */
bool mtHasDisplay();

/** Writes `file` (or file-surface.png and file-volume.png for mode "both"). Throws mtCliError. */
void mtRender(vtkDataSet* data, const mtRenderSettings& settings, const std::string& file);

/** The channel as a CFD user looks at it: the mid-height plane colored by speed, the cylinder,
 * and streamlines seeded upstream, traced through our locator, all ray traced by our surface
 * mapper; with TreeLayer, the outlines of the tree's leaves in the plane too. Returns the
 * seconds of the frame. Throws mtCliError. */
double mtRenderFlow(
  vtkUnstructuredGrid* grid, const mtRenderSettings& settings, const std::string& file);

/** The channel's speed |velocity| volume rendered near the cylinder by our volume mapper, with a
 * transfer function in units of the free stream: the free stream clear, slow flow blue, fast
 * flow red. Returns the seconds of the frame. Throws mtCliError. */
double mtRenderSpeedVolume(
  vtkUnstructuredGrid* grid, const mtRenderSettings& settings, const std::string& file);

#endif
