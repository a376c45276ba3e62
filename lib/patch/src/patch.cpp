#include "kfgi/patch.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "kfgi/db.h"
#include "kfgi/error.h"

namespace kfgi {

namespace {

bool isId(const std::string& s, char prefix = 's') {
  if (s.size() < 13 || s[0] != prefix) return false;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const char c = s[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || c == '-')) return false;
  }
  return true;
}

std::string excerpt(const std::string& text, std::size_t max = 48) {
  std::string one;
  bool space = false;
  for (char c : text) {
    if (c == '\n' || c == '\t' || c == ' ' || c == '\r') {
      space = !one.empty();
      continue;
    }
    if (space) one += ' ';
    space = false;
    one += c;
  }
  if (one.size() > max) one = one.substr(0, max - 3) + "...";
  return one;
}

std::string where(const Index& index, const Statement& s) {
  const SourceFile* f = index.findFile(s.fileId);
  return (f ? f->path : "?") + ":" + std::to_string(s.lineBegin);
}

std::string where(const Index& index, const Site& s) {
  const SourceFile* f = index.findFile(s.fileId);
  return (f ? f->path : "?") + ":" + std::to_string(s.line) + ":" + std::to_string(s.col);
}

}  // namespace

bool isSiteEdit(Edit::Kind k) { return k == Edit::Kind::Literal || k == Edit::Kind::Operator; }

const char* editVerb(Edit::Kind k) {
  switch (k) {
    case Edit::Kind::Delete:
      return "delete";
    case Edit::Kind::Insert:
      return "insert";
    case Edit::Kind::Replace:
      return "replace";
    case Edit::Kind::Literal:
      return "literal";
    case Edit::Kind::Operator:
      return "operator";
  }
  return "?";
}

std::string describeEdit(const Edit& e, const Index& index) {
  if (isSiteEdit(e.kind)) {
    const Site* x = index.findSite(e.target);
    if (!x) return std::string(editVerb(e.kind)) + " " + e.target + " (unknown site)";
    const Statement* st = index.findStatement(x->statementId);
    return where(index, *x) + " " + x->text + " -> " + e.ingredient +
           " in: " + (st ? excerpt(st->text, 60) : "?");
  }
  const Statement* t = index.findStatement(e.target);
  const Statement* i = e.ingredient.empty() ? nullptr : index.findStatement(e.ingredient);
  if (!t) return std::string(editVerb(e.kind)) + " " + e.target + " (unknown statement)";
  std::string line = where(index, *t) + " " + excerpt(t->text);
  if (i) line += "  <-  " + where(index, *i) + " " + excerpt(i->text);
  return line;
}

std::string printPatch(const Patch& patch, const Index* index) {
  std::ostringstream out;
  for (const Edit& e : patch.edits) {
    std::string line;
    switch (e.kind) {
      case Edit::Kind::Delete:
        line = "delete " + e.target;
        break;
      case Edit::Kind::Insert:
        line = "insert " + e.ingredient + " before " + e.target;
        break;
      case Edit::Kind::Replace:
        line = "replace " + e.target + " with " + e.ingredient;
        break;
      case Edit::Kind::Literal:
        line = "literal " + e.target + " " + e.ingredient;
        break;
      case Edit::Kind::Operator:
        line = "operator " + e.target + " " + e.ingredient;
        break;
    }
    const bool known = index && (isSiteEdit(e.kind) ? index->findSite(e.target) != nullptr
                                                    : index->findStatement(e.target) != nullptr);
    if (known) {
      line.resize(std::max<std::size_t>(line.size(), 44), ' ');
      line += "  # " + describeEdit(e, *index);
    }
    out << line << "\n";
  }
  return out.str();
}

namespace {
// A word of the patch as an error message shows it: printable ASCII as it is, other bytes as
// \xNN, and at most 40 of them (a binary file is not echoed to the terminal).
std::string shown(const std::string& word) {
  std::string out;
  for (std::size_t i = 0; i < word.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(word[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return word.size() > 40 ? out + "..." : out;
}
}  // namespace

constexpr std::size_t kLongestWord = 256;

Patch parsePatch(const std::string& text, const std::string& origin) {
  Patch p;
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    // A carriage return with text after it: lines that end in CR alone (CRLF's CR ends a line).
    const std::size_t cr = raw.find('\r');
    if (cr != std::string::npos && raw.find_first_not_of(" \t\r", cr) < raw.find('#')) {
      throw Error(origin + ":" + std::to_string(lineNo) + ": a carriage return (\\r) at byte " +
                  std::to_string(cr + 1) +
                  " with more text after it: the file's lines end in CR alone; end them in LF "
                  "(tr '\\r' '\\n')");
    }
    const std::string line = raw.substr(0, raw.find('#'));
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    const std::string at = origin + ":" + std::to_string(lineNo) + ": ";
    // (Ids are 13 to about 20 characters, literals and operators shorter than this.)
    for (const auto& x : w) {
      if (x.size() > kLongestWord) {
        throw Error(at + "'" + shown(x) + "' is " + std::to_string(x.size()) +
                    " bytes long: not an id, a literal or an operator");
      }
    }
    Edit e;
    e.line = lineNo;
    if (w[0] == "delete") {
      if (w.size() != 2) throw Error(at + "expected 'delete ID'");
      e.kind = Edit::Kind::Delete;
      e.target = w[1];
    } else if (w[0] == "insert") {
      if (w.size() != 4 || w[2] != "before") throw Error(at + "expected 'insert ID before ID'");
      e.kind = Edit::Kind::Insert;
      e.ingredient = w[1];
      e.target = w[3];
    } else if (w[0] == "replace") {
      if (w.size() != 4 || w[2] != "with") throw Error(at + "expected 'replace ID with ID'");
      e.kind = Edit::Kind::Replace;
      e.target = w[1];
      e.ingredient = w[3];
    } else if (w[0] == "literal" || w[0] == "operator") {
      const bool literal = w[0] == "literal";
      if (w.size() != 3)
        throw Error(at + "expected '" + w[0] + " ID " + (literal ? "LITERAL'" : "OPERATOR'"));
      e.kind = literal ? Edit::Kind::Literal : Edit::Kind::Operator;
      e.target = w[1];
      e.ingredient = w[2];
      if (!isId(e.target, literal ? 'l' : 'o')) {
        throw Error(at + "'" + shown(e.target) + "' is not " +
                    (literal ? "a literal" : "an operator") + " site id");
      }
      p.edits.push_back(e);
      continue;
    } else {
      throw Error(at + "unknown edit '" + shown(w[0]) +
                  "' (expected delete, insert, replace, literal or operator)");
    }
    for (const std::string* id : {&e.target, &e.ingredient}) {
      if (!id->empty() && !isId(*id))
        throw Error(at + "'" + shown(*id) + "' is not a statement id");
    }
    p.edits.push_back(e);
  }
  return p;
}

std::vector<std::string> checkPatch(const Patch& patch, const Index& index,
                                    const std::string& origin,
                                    const std::function<std::string(const std::string&)>& history) {
  std::vector<std::string> problems;
  const EditRules rules(index);
  for (std::size_t k = 0; k < patch.edits.size(); ++k) {
    const Edit& e = patch.edits[k];
    const std::string at = origin + ":" +
                           std::to_string(e.line ? e.line : static_cast<int>(k + 1)) + ": " +
                           editVerb(e.kind) + ": ";
    if (isSiteEdit(e.kind)) {
      const Site* x = index.findSite(e.target);
      const bool literal = e.kind == Edit::Kind::Literal;
      if (!x || x->kind != (literal ? "literal" : "operator")) {
        problems.push_back(at + "unknown " + (literal ? "literal" : "operator") + " site " +
                           e.target +
                           " (the file changed since the patch was made, or the id is wrong)");
        continue;
      }
      const std::string place = " (" + where(index, *x) + ")";
      if (literal) {
        const std::string why = literalProblem(e.ingredient, x->type);
        if (!why.empty()) problems.push_back(at + why + place);
      } else {
        const auto& cls = operatorClass(x->type);
        if (std::find(cls.begin(), cls.end(), e.ingredient) == cls.end()) {
          std::string members;
          for (const auto& o : cls) members += (members.empty() ? "" : " ") + o;
          problems.push_back(at + "'" + e.ingredient + "' is not in the class of " + x->text +
                             " (" + x->type + ": " + members + ")" + place);
        }
      }
      continue;
    }
    bool known = true;
    for (const std::string* id : {&e.target, &e.ingredient}) {
      if (id->empty() || index.findStatement(*id)) continue;
      known = false;
      const std::string oldFile = history ? history(*id) : "";
      if (!oldFile.empty()) {
        problems.push_back(
            at + *id + " is stale: it is in an older version of " + oldFile +
            ", not in the current index (re-make the patch against the current file)");
      } else {
        problems.push_back(at + "unknown statement " + *id);
      }
    }
    if (!known) continue;
    const Statement& t = *index.findStatement(e.target);
    const std::string file = index.findFile(t.fileId) ? index.findFile(t.fileId)->path : "?";
    if (e.kind == Edit::Kind::Delete && t.slot != Slot::Stmt) {
      problems.push_back(at + "a " + toString(t.slot) + " slot (" + file + ":" +
                         std::to_string(t.lineBegin) + ") can be replaced, not deleted");
    }
    const std::string place = " (" + file + ":" + std::to_string(t.lineBegin) + ")";
    const Statement* i = e.ingredient.empty() ? nullptr : index.findStatement(e.ingredient);
    if (i && i->slot != t.slot) {
      problems.push_back(at + "wrong slot kind: " + toString(i->slot) + " " + e.ingredient +
                         " cannot go into " + toString(t.slot) + " " + e.target + place);
      continue;
    }
    // The scope rules the search draws edits with: a hand-written edit must keep them too.
    std::string why;
    const bool allowed = e.kind == Edit::Kind::Delete
                             ? t.slot != Slot::Stmt || rules.canDelete(t, &why)
                         : e.kind == Edit::Kind::Insert ? rules.canInsertBefore(t, *i, &why)
                                                        : rules.canReplace(t, *i, &why);
    if (!allowed) problems.push_back(at + why + place);
  }
  return problems;
}

Patch loadCheckedPatch(const std::string& path, const Index& index, const MutationDb& db) {
  std::stringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      throw Error(path + ": a folder, not a patch file (a run's member is RUN/pareto/NNN.patch)");
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open patch");
    text << in.rdbuf();
    if (in.bad()) throw Error(path + ": cannot read patch");
  }
  const Patch p = parsePatch(text.str(), path);
  std::size_t unknown = 0;
  const auto problems = checkPatch(p, index, path, [&](const std::string& id) {
    const auto versions = db.statementHistory(id);
    if (versions.empty()) ++unknown;
    return versions.empty() ? std::string() : versions.back().filePath;
  });
  if (!problems.empty()) {
    std::string all;
    for (const auto& m : problems) {
      if (!all.empty()) all += '\n';
      all += m;
    }
    // No id of it ever indexed here: most likely a patch of another target (or database).
    if (unknown > 0 && unknown == problems.size() && unknown >= p.edits.size()) {
      const std::string target = db.indexedTarget();
      all += "\n" + path + ": none of its statements was ever indexed in " + db.path() +
             (target.empty() ? std::string() : ", the database of target '" + target + "'") +
             ": a patch of another target or database?";
    }
    throw Error(all);
  }
  return p;
}

namespace {

struct Splice {
  unsigned begin, end;  // original range replaced (begin == end: pure insertion)
  std::string text;
  int order;  // edit index, for a stable order at one offset
};

// Start of the line holding `offset` when only spaces and tabs precede it there, else offset.
unsigned lineStartIfAlone(const std::string& src, unsigned offset) {
  unsigned start = offset;
  while (start > 0 && (src[start - 1] == ' ' || src[start - 1] == '\t')) --start;
  return (start == 0 || src[start - 1] == '\n') ? start : offset;
}

// [b, e) grown to whole lines when the statement is alone on them.
std::pair<unsigned, unsigned> wholeLines(const std::string& src, unsigned b, unsigned e) {
  unsigned start = b;
  while (start > 0 && (src[start - 1] == ' ' || src[start - 1] == '\t')) --start;
  if (start > 0 && src[start - 1] != '\n') return {b, e};
  unsigned stop = e;
  while (stop < src.size() && (src[stop] == ' ' || src[stop] == '\t' || src[stop] == '\r')) ++stop;
  if (stop < src.size() && src[stop] != '\n') return {b, e};
  return {start, stop < src.size() ? stop + 1 : stop};
}

}  // namespace

std::vector<int> firstWithSameHash(const std::vector<std::string>& hashes) {
  std::map<std::string, int> first;
  std::vector<int> out;
  for (std::size_t k = 0; k < hashes.size(); ++k) {
    const auto [at, isNew] = first.emplace(hashes[k], static_cast<int>(k));
    out.push_back(isNew ? -1 : at->second);
  }
  return out;
}

namespace {

// The splices of a patch being applied, and what earlier edits took: GISMOE's conflict rule.
class Splicer {
 public:
  // Why a site edit cannot be made after the earlier edits ("" when it can).
  std::string siteConflict(const Site& x) {
    std::string why;
    for (const Taken& r : removed_[x.fileId]) {
      if (x.begin < r.end && r.begin < x.end)
        why = "its statement was already removed or replaced by an earlier edit";
    }
    for (const Taken& r : changed_[x.fileId]) {
      if (x.begin < r.end && r.begin < x.end) why = "an earlier edit already changed this site";
    }
    return why;
  }
  void site(const Site& x, const std::string& text, int k) {
    splices_[x.fileId].push_back({x.begin, x.end, text, k});
    changed_[x.fileId].push_back({x.begin, x.end});
  }
  // Why a statement edit cannot be made after the earlier edits ("" when it can).
  std::string statementConflict(const Statement& t, Edit::Kind kind) {
    std::string why;
    for (const Taken& r : removed_[t.fileId]) {
      if (t.begin < r.end && r.begin < t.end)
        why = "its target was already removed or replaced by an earlier edit";
    }
    if (why.empty() && kind != Edit::Kind::Insert) {
      for (unsigned p : insertedAt_[t.fileId]) {
        if (p > t.begin && p < t.end) why = "an earlier edit inserted into its target";
      }
      for (const Taken& r : changed_[t.fileId]) {
        if (t.begin < r.end && r.begin < t.end)
          why = "an earlier edit changed a literal or operator in its target";
      }
    }
    return why;
  }
  void statement(const Edit& e, const Statement& t, const Statement* in, const std::string& src,
                 int k) {
    const int file = t.fileId;
    switch (e.kind) {
      case Edit::Kind::Delete: {
        const auto [b, end] = wholeLines(src, t.begin, t.end);
        splices_[file].push_back({b, end, "", k});
        removed_[file].push_back({t.begin, t.end});
        break;
      }
      case Edit::Kind::Replace:
        splices_[file].push_back({t.begin, t.end, in->text, k});
        removed_[file].push_back({t.begin, t.end});
        break;
      case Edit::Kind::Insert: {
        // On a line of its own, the new statement gets a line of its own with the target's
        // indentation; otherwise it goes right before the target, followed by a newline.
        const unsigned at = lineStartIfAlone(src, t.begin);
        const std::string text =
            at < t.begin ? src.substr(at, t.begin - at) + in->text + "\n" : in->text + "\n";
        splices_[file].push_back({at, at, text, k});
        insertedAt_[file].push_back(t.begin);
        break;
      }
      case Edit::Kind::Literal:
      case Edit::Kind::Operator:
        break;  // site edits: site()
    }
  }
  // The file's text with its splices made.
  std::string apply(const SourceFile& f) {
    auto it = splices_.find(f.id);
    if (it == splices_.end()) return f.content;
    auto& list = it->second;
    // Pure insertions at an offset come before a removal starting there; edits in order.
    std::stable_sort(list.begin(), list.end(), [](const Splice& a, const Splice& b) {
      if (a.begin != b.begin) return a.begin < b.begin;
      const bool ai = a.begin == a.end, bi = b.begin == b.end;
      if (ai != bi) return ai;
      return a.order < b.order;
    });
    const std::string& text = f.content;
    std::string out;
    out.reserve(text.size() + 256);
    unsigned pos = 0;
    for (const Splice& s : list) {
      if (s.begin < pos)
        throw Error(f.path + ": overlapping splices (a kfgi bug): edit " +
                    std::to_string(s.order + 1));
      out.append(text, pos, s.begin - pos);
      out += s.text;
      pos = s.end;
    }
    out.append(text, pos, std::string::npos);
    return out;
  }

 private:
  struct Taken {
    unsigned begin, end;
  };
  std::map<int, std::vector<Taken>> removed_;        // per file: ranges deleted or replaced
  std::map<int, std::vector<unsigned>> insertedAt_;  // per file: insertion points
  std::map<int, std::vector<Splice>> splices_;
  std::map<int, std::vector<Taken>> changed_;  // per file: literal and operator sites edited
};

}  // namespace

Variant applyPatch(const Patch& patch, const Index& index) {
  Variant v;
  Splicer splicer;
  for (std::size_t k = 0; k < patch.edits.size(); ++k) {
    const Edit& e = patch.edits[k];
    const int order = static_cast<int>(k);
    std::string why;
    if (isSiteEdit(e.kind)) {
      const Site* x = index.findSite(e.target);
      if (!x)
        throw Error("edit " + std::to_string(k + 1) + ": unknown site " + e.target +
                    " (run kf-patch check)");
      why = splicer.siteConflict(*x);
      if (why.empty()) splicer.site(*x, e.ingredient, order);
    } else {
      const Statement* t = index.findStatement(e.target);
      const Statement* in = e.ingredient.empty() ? nullptr : index.findStatement(e.ingredient);
      if (!t || (!e.ingredient.empty() && !in)) {
        throw Error("edit " + std::to_string(k + 1) + ": unknown statement " +
                    (t ? e.ingredient : e.target) + " (run kf-patch check)");
      }
      why = splicer.statementConflict(*t, e.kind);
      if (why.empty()) splicer.statement(e, *t, in, index.findFile(t->fileId)->content, order);
    }
    if (why.empty())
      v.applied.push_back(order);
    else
      v.skipped.emplace_back(order, why);
  }
  std::string all;
  for (const SourceFile& f : index.files) {
    std::string text = splicer.apply(f);
    all += f.path;
    all += '\0';
    all += text;
    all += '\0';
    v.files[f.path] = std::move(text);
  }
  v.hash = contentHash(all);
  return v;
}

}  // namespace kfgi
