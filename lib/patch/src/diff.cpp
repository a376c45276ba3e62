// Unified diffs by Myers' O((N+M)D) algorithm on lines.
#include <algorithm>
#include <string>
#include <vector>

#include "kfgi/patch.h"

namespace kfgi {

namespace {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string::npos ? text.size() : nl + 1;
    lines.push_back(text.substr(start, end - start));
    start = end;
  }
  return lines;
}

enum class Op { Equal, Delete, Insert };

// The shortest edit script from a to b, as one op per line.
std::vector<Op> shortestEditScript(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size()), max = n + m;
  std::vector<int> v(2 * max + 2, 0);
  std::vector<std::vector<int>> trace;
  int dFound = -1;
  for (int d = 0; d <= max && dFound < 0; ++d) {
    trace.push_back(v);
    for (int k = -d; k <= d; k += 2) {
      int x = (k == -d || (k != d && v[k - 1 + max] < v[k + 1 + max])) ? v[k + 1 + max] : v[k - 1 + max] + 1;
      int y = x - k;
      while (x < n && y < m && a[x] == b[y]) ++x, ++y;
      v[k + max] = x;
      if (x >= n && y >= m) {
        dFound = d;
        break;
      }
    }
  }
  std::vector<Op> ops;
  int x = n, y = m;
  for (int d = dFound; d > 0; --d) {
    const std::vector<int>& vd = trace[d];
    const int k = x - y;
    const bool down = k == -d || (k != d && vd[k - 1 + max] < vd[k + 1 + max]);
    const int prevK = down ? k + 1 : k - 1;
    const int prevX = vd[prevK + max], prevY = prevX - prevK;
    while (x > prevX && y > prevY) ops.push_back(Op::Equal), --x, --y;
    ops.push_back(down ? Op::Insert : Op::Delete);
    x = prevX;
    y = prevY;
  }
  while (x > 0 && y > 0) ops.push_back(Op::Equal), --x, --y;
  std::reverse(ops.begin(), ops.end());
  return ops;
}

void appendLine(std::string& out, char mark, const std::string& line) {
  out += mark;
  out += line;
  if (line.empty() || line.back() != '\n') out += "\n\\ No newline at end of file\n";
}

std::string range(int start, int count) {
  // A hunk side of no lines names the line before it.
  return std::to_string(count == 0 ? start : start + 1) + "," + std::to_string(count);
}

}  // namespace

std::string unifiedDiff(const std::string& path, const std::string& before, const std::string& after, int context) {
  if (before == after) return "";
  const auto a = splitLines(before), b = splitLines(after);
  const auto ops = shortestEditScript(a, b);
  // Positions in a and b before each op.
  std::vector<int> ai(ops.size() + 1), bi(ops.size() + 1);
  for (std::size_t i = 0; i < ops.size(); ++i) {
    ai[i + 1] = ai[i] + (ops[i] != Op::Insert);
    bi[i + 1] = bi[i] + (ops[i] != Op::Delete);
  }
  std::string out = "--- a/" + path + "\n+++ b/" + path + "\n";
  std::size_t i = 0;
  while (i < ops.size()) {
    while (i < ops.size() && ops[i] == Op::Equal) ++i;
    if (i == ops.size()) break;
    // A hunk: from `context` lines before the change to `context` after the last change that
    // is at most 2 * context lines from the next.
    const std::size_t first = i >= static_cast<std::size_t>(context) ? i - context : 0;
    std::size_t last = i;  // one past the last change
    for (std::size_t j = i; j < ops.size(); ++j) {
      if (ops[j] != Op::Equal) last = j + 1;
      else if (j - last >= static_cast<std::size_t>(2 * context)) break;
    }
    const std::size_t end = std::min(ops.size(), last + context);
    out += "@@ -" + range(ai[first], ai[end] - ai[first]) + " +" + range(bi[first], bi[end] - bi[first]) + " @@\n";
    for (std::size_t j = first; j < end; ++j) {
      if (ops[j] == Op::Equal) appendLine(out, ' ', a[ai[j]]);
      else if (ops[j] == Op::Delete) appendLine(out, '-', a[ai[j]]);
      else appendLine(out, '+', b[bi[j]]);
    }
    i = end;
  }
  return out;
}

std::string unifiedDiff(const Index& index, const Variant& variant, int context) {
  std::string out;
  for (const SourceFile& f : index.files) {
    const auto it = variant.files.find(f.path);
    if (it != variant.files.end()) out += unifiedDiff(f.path, f.content, it->second, context);
  }
  return out;
}

}  // namespace kfgi
