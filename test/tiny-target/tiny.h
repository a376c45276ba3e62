// The tiny second target: a few functions that build in a second and give deterministic
// metrics (operation counts as "pipeline times"), so the engine is tested fast and generically.
#pragma once

#include <vector>

extern long g_prepareOps, g_solveOps, g_untracked;
extern const char* g_outsidePath;   // set by main: a file outside the workspace
extern const char* g_databasePath;  // set by main: the mutation database

double prepare(std::vector<double>& data);
double solve(const std::vector<double>& data);
void hazards();
