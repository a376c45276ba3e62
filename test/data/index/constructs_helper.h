// A header with a function body: reported as skipped, not indexed (only the given files are).
#pragma once
inline int clampToByte(int v) { return v < 0 ? 0 : (v > 255 ? 255 : v); }
