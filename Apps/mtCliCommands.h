/**
 * @file mtCliCommands.h
 * @brief The matrixtree subcommands: the main job, locate, probe, render. Each returns the exit
 *        code and throws mtCliError for bad arguments (2) or failed work (1).
 */
#ifndef mtCliCommands_h
#define mtCliCommands_h

#include <string>
#include <vector>

int mtMainJob(const std::vector<std::string>& args);
int mtLocateCommand(const std::vector<std::string>& args);
int mtProbeCommand(const std::vector<std::string>& args);
int mtRenderCommand(const std::vector<std::string>& args);

#endif
