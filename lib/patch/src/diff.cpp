// Unified diffs by Myers' O((N+M)D) algorithm on lines, in linear space.
#include <algorithm>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "kfgi/patch.h"

namespace kfgi {

namespace {

// Views into `text`, which must outlive them.
std::vector<std::string_view> splitLines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string::npos ? text.size() : nl + 1;
    lines.push_back(std::string_view(text).substr(start, end - start));
    start = end;
  }
  return lines;
}

enum class Op { Equal, Delete, Insert };

// A shortest edit script in linear space: Myers' middle snake (the bisection of his 1986 paper,
// section 4b), divide and conquer, with common prefixes and suffixes stripped at every level.
// Lines are compared as integers (equal lines, equal ids).
class EditScript {
 public:
  EditScript(std::vector<int> a, std::vector<int> b) : a_(std::move(a)), b_(std::move(b)) {
    ops_.reserve(a_.size() + b_.size());
    diff(0, static_cast<int>(a_.size()), 0, static_cast<int>(b_.size()));
  }
  std::vector<Op> take() { return std::move(ops_); }

 private:
  void emit(Op op, int count) { ops_.insert(ops_.end(), static_cast<std::size_t>(count), op); }

  void diff(int aLo, int aHi, int bLo, int bHi) {
    int prefix = 0, suffix = 0;
    while (aLo < aHi && bLo < bHi && a_[aLo] == b_[bLo]) ++aLo, ++bLo, ++prefix;
    while (aLo < aHi && bLo < bHi && a_[aHi - 1] == b_[bHi - 1]) --aHi, --bHi, ++suffix;
    emit(Op::Equal, prefix);
    if (aLo == aHi) {
      emit(Op::Insert, bHi - bLo);
    } else if (bLo == bHi) {
      emit(Op::Delete, aHi - aLo);
    } else {
      const auto [x, y] = middle(aLo, aHi, bLo, bHi);
      if ((x == aLo && y == bLo) || (x == aHi && y == bHi)) {  // (cannot happen; never loop)
        emit(Op::Delete, aHi - aLo);
        emit(Op::Insert, bHi - bLo);
      } else {
        diff(aLo, x, bLo, y);
        diff(x, aHi, y, bHi);
      }
    }
    emit(Op::Equal, suffix);
  }

  // A point (x, y) on a shortest path from (aLo, bLo) to (aHi, bHi): where a forward and a
  // reverse furthest-reaching path first overlap. O(n + m) memory, freed before recursing.
  std::pair<int, int> middle(int aLo, int aHi, int bLo, int bHi) const {
    const int n = aHi - aLo, m = bHi - bLo, maxD = (n + m + 1) / 2, offset = maxD + 1;
    std::vector<int> fwd(2 * static_cast<std::size_t>(maxD) + 3, -1), rev(fwd.size(), -1);
    fwd[offset + 1] = 0;
    rev[offset + 1] = 0;
    const int delta = n - m;
    const bool oddDelta = delta % 2 != 0;
    // Diagonals that left the grid are not extended again.
    int fStart = 0, fEnd = 0, rStart = 0, rEnd = 0;
    const auto size = static_cast<int>(fwd.size());
    for (int d = 0; d < maxD + 1; ++d) {
      for (int k = -d + fStart; k <= d - fEnd; k += 2) {
        const int i = offset + k;
        int x = (k == -d || (k != d && fwd[i - 1] < fwd[i + 1])) ? fwd[i + 1] : fwd[i - 1] + 1;
        int y = x - k;
        while (x < n && y < m && a_[aLo + x] == b_[bLo + y]) ++x, ++y;
        fwd[i] = x;
        if (x > n) {
          fEnd += 2;
        } else if (y > m) {
          fStart += 2;
        } else if (oddDelta) {
          const int j = offset + delta - k;
          if (j >= 0 && j < size && rev[j] != -1 && x >= n - rev[j]) return {aLo + x, bLo + y};
        }
      }
      for (int k = -d + rStart; k <= d - rEnd; k += 2) {
        const int i = offset + k;
        int x = (k == -d || (k != d && rev[i - 1] < rev[i + 1])) ? rev[i + 1] : rev[i - 1] + 1;
        int y = x - k;
        while (x < n && y < m && a_[aHi - 1 - x] == b_[bHi - 1 - y]) ++x, ++y;
        rev[i] = x;
        if (x > n) {
          rEnd += 2;
        } else if (y > m) {
          rStart += 2;
        } else if (!oddDelta) {
          const int j = offset + delta - k;
          if (j >= 0 && j < size && fwd[j] != -1) {
            const int fx = fwd[j], fy = fx - (j - offset);
            if (fx >= n - x) return {aLo + fx, bLo + fy};
          }
        }
      }
    }
    return {aLo, bLo};  // (no overlap: not reached for a valid input)
  }

  std::vector<int> a_, b_;
  std::vector<Op> ops_;
};

std::vector<Op> shortestEditScript(const std::vector<std::string_view>& a,
                                   const std::vector<std::string_view>& b) {
  std::unordered_map<std::string_view, int> ids;
  auto intern = [&](const std::vector<std::string_view>& lines) {
    std::vector<int> out;
    out.reserve(lines.size());
    for (const auto& l : lines)
      out.push_back(ids.emplace(l, static_cast<int>(ids.size())).first->second);
    return out;
  };
  std::vector<int> ia = intern(a), ib = intern(b);
  return EditScript(std::move(ia), std::move(ib)).take();
}

void appendLine(std::string& out, char mark, std::string_view line) {
  out += mark;
  out += line;
  if (line.empty() || line.back() != '\n') out += "\n\\ No newline at end of file\n";
}

std::string range(int start, int count) {
  // A hunk side of no lines names the line before it.
  return std::to_string(count == 0 ? start : start + 1) + "," + std::to_string(count);
}

}  // namespace

std::string unifiedDiff(const std::string& path, const std::string& before,
                        const std::string& after, int context) {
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
      if (ops[j] != Op::Equal)
        last = j + 1;
      else if (j - last >= 2 * static_cast<std::size_t>(context))
        break;
    }
    const std::size_t end = std::min(ops.size(), last + context);
    out += "@@ -" + range(ai[first], ai[end] - ai[first]) + " +" +
           range(bi[first], bi[end] - bi[first]) + " @@\n";
    for (std::size_t j = first; j < end; ++j) {
      if (ops[j] == Op::Equal)
        appendLine(out, ' ', a[ai[j]]);
      else if (ops[j] == Op::Delete)
        appendLine(out, '-', a[ai[j]]);
      else
        appendLine(out, '+', b[bi[j]]);
    }
    i = end;
  }
  return out;
}

std::vector<int> lineMap(const std::string& before, const std::string& after) {
  const auto a = splitLines(before), b = splitLines(after);
  const auto ops = shortestEditScript(a, b);
  std::vector<int> map(b.size() + 1, 0);
  std::unordered_map<std::string_view, int> firstWithText;  // trimmed text -> its first line
  auto trimmed = [](std::string_view l) {
    const std::size_t s = l.find_first_not_of(" \t\r\n"), e = l.find_last_not_of(" \t\r\n");
    return s == std::string_view::npos ? std::string_view() : l.substr(s, e - s + 1);
  };
  for (std::size_t k = a.size(); k-- > 0;) firstWithText[trimmed(a[k])] = static_cast<int>(k) + 1;
  std::size_t i = 0, ai = 0, bi = 0;
  while (i < ops.size()) {
    if (ops[i] == Op::Equal) {
      map[++bi] = static_cast<int>(++ai);
      ++i;
      continue;
    }
    // A change: its k-th new line stands for its k-th old one; new lines beyond them for an
    // old line of the same text anywhere (a copied statement), else for none.
    std::vector<int> removed, added;
    for (; i < ops.size() && ops[i] != Op::Equal; ++i) {
      if (ops[i] == Op::Delete)
        removed.push_back(static_cast<int>(++ai));
      else
        added.push_back(static_cast<int>(++bi));
    }
    for (std::size_t k = 0; k < added.size(); ++k) {
      const auto same = firstWithText.find(trimmed(b[added[k] - 1]));
      if (same != firstWithText.end() && !same->first.empty())
        map[added[k]] = same->second;
      else if (k < removed.size())
        map[added[k]] = removed[k];
    }
  }
  return map;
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
