// What the report and the comparison both write: numbers as text and gnuplot's settings.
// Internal to lib/report.
#pragma once

#include <string>
#include <vector>

#include "kfgi/objectives.h"

namespace kfgi::figures {

std::string num(double v, const char* f = "%.2f");  // "?" when not finite
std::string signedPct(double v);                    // "+1.23 %"; "n/a" when not finite
// gnuplot ranges for points on (cost gain, accuracy gain), never below -100 %: a variant that
// ruins accuracy (a gain of -1e8 %) would squash everything else into a line. `hidden` counts
// those left out.
std::string axisRanges(const std::vector<Objectives>& points, int& hidden);
std::string hiddenNote(int hidden);  // what the figure's title says of those
extern const char* const kPng;       // the terminal every figure is drawn with

}  // namespace kfgi::figures
