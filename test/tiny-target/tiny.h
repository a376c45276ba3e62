// The tiny second target: a few functions that build in a second and give deterministic
// metrics (operation counts as "pipeline times"), so the engine is tested fast and generically.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

// A series whose every element access is counted, in a counter that lives outside the mutated
// file: an edit lowers a pipeline's count only by doing less work, never by skipping the count.
class Series {
 public:
  explicit Series(std::vector<double> values) : v_(std::move(values)) {}
  void countInto(long* ops) { ops_ = ops; }
  double& operator[](std::size_t i) {
    ++*ops_;
    return v_[i];
  }
  double operator[](std::size_t i) const {
    ++*ops_;
    return v_[i];
  }
  std::size_t size() const { return v_.size(); }

 private:
  std::vector<double> v_;
  long* ops_ = nullptr;
};

extern long g_untracked;
extern const char* g_outsidePath;   // set by main: a file outside the workspace
extern const char* g_databasePath;  // set by main: the mutation database

double prepare(Series& data);
double solve(const Series& data);
void hazards();
