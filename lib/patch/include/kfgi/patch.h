// Patches: the individual of the search and what a person reviews. Edits name statements by
// their stable ids; applying a patch splices byte ranges of the indexed sources (no reparse).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "kfgi/edit_rules.h"
#include "kfgi/index_model.h"

namespace kfgi {

struct Edit {
  // Statement edits (target a statement or slot id) and site edits (target a Site id):
  // Literal puts another numeric literal of the site's type there, Operator another operator
  // of the site's class.
  enum class Kind { Delete, Insert, Replace, Literal, Operator };
  Kind kind = Kind::Delete;
  std::string target;      // the statement (or slot) or site edited
  std::string ingredient;  // Insert: inserted before target; Replace: put in its place;
                           // Literal, Operator: the new literal or operator text
  int line = 0;            // line in the patch text it was read from (0: made in memory)
  bool operator==(const Edit& o) const {
    return kind == o.kind && target == o.target && ingredient == o.ingredient;
  }
};

struct Patch {
  std::vector<Edit> edits;
  bool operator==(const Patch& o) const { return edits == o.edits; }
};

bool isSiteEdit(Edit::Kind k);
const char* editVerb(Edit::Kind k);  // delete insert replace literal operator
// One line a person reads: the edit, where, and the code it changes.
std::string describeEdit(const Edit& e, const Index& index);

// Text form, one edit per line, a comment with file:line and an excerpt of each statement:
//   delete s0123456789ab          # target-kfusion/src/kernels.cpp:120  sum += factor;
//   insert s... before s...       # kernels.cpp:88 -> kernels.cpp:120  ...
//   replace s... with s...        # ...
//   literal l0123456789ab 0.4f    # kernels.cpp:97:17 0.8f -> 0.4f in: fTT < 0.8f
//   operator o0123456789ab <=     # kernels.cpp:97:14 < -> <= in: fTT < 0.8f
// With an index the comments are written; parse ignores comments and blank lines.
std::string printPatch(const Patch& patch, const Index* index = nullptr);
// Throws kfgi::Error "ORIGIN:LINE: ..." on an unknown edit kind, a bad id or a truncated line.
Patch parsePatch(const std::string& text, const std::string& origin);

// Checks every edit against the current index: ids known, slot kinds compatible, the scope
// rules of EditRules kept (a drawn edit always keeps them; a hand-written one may not).
// `history` gives the file an id unknown to the index was in, in an older version ("" when
// never seen): such an edit is stale.
// Returns one message per problem ("ORIGIN:LINE: ..."), empty when the patch is valid.
std::vector<std::string> checkPatch(
    const Patch& patch, const Index& index, const std::string& origin,
    const std::function<std::string(const std::string&)>& history = nullptr);

class MutationDb;
// Reads a patch file ("-": stdin), parses it and checks it against `index`, stale ids named
// through the database's statement history. Throws kfgi::Error with every problem, one a line.
Patch loadCheckedPatch(const std::string& path, const Index& index, const MutationDb& db);

struct Variant {
  std::map<std::string, std::string> files;          // path -> text, every indexed file
  std::string hash;                                  // content hash of all texts (and paths)
  std::vector<int> applied;                          // indices of the edits applied
  std::vector<std::pair<int, std::string>> skipped;  // edit index, why
};

// Applies edits in order to the original sources. GISMOE's rule for conflicts: an edit whose
// target was already removed or replaced by an earlier edit (or that would cut through one)
// is skipped and reported, never half-applied. Inserted statements get a newline and the
// target's indentation; a deleted statement alone on its lines takes its lines with it.
// Throws kfgi::Error when an edit names an id the index does not have.
Variant applyPatch(const Patch& patch, const Index& index);

// For each variant of a batch (by its hash), the first earlier one with the same code, or -1:
// a batch builds and runs each distinct variant once.
std::vector<int> firstWithSameHash(const std::vector<std::string>& hashes);

// Unified diffs (3 lines of context, a/ and b/ prefixes) of every file the variant changes,
// as `git apply` and `patch -p1` take them. Empty when nothing changes.
std::string unifiedDiff(const Index& index, const Variant& variant, int context = 3);
std::string unifiedDiff(const std::string& path, const std::string& before,
                        const std::string& after, int context = 3);

// For each line of `after` (1-based; element 0 unused), the line of `before` it stands for, or
// 0: an unchanged line its old place; a line of a change whose text is an old line's (a copied
// statement) that line; else, the k-th new line of a change its k-th old line (a literal or
// operator changed in place); else none (a deleted line stands for nothing).
std::vector<int> lineMap(const std::string& before, const std::string& after);

// Site edits' values. The operators an operator of `cls` may become (itself included; empty
// for an unknown class), and whether `text` is a literal that may stand where a literal of
// `type` is (decimal or floating forms of that type; "" when it may, else why not).
const std::vector<std::string>& operatorClass(const std::string& cls);
std::string literalProblem(const std::string& text, const std::string& type);
// The literals a literal site may become: the other values of its type in its function, and
// its value scaled (x0.5, x0.75, x1.5, x2 for floating types; +-1, x2, /2 for integers), each
// as a literal of its type; never itself.
std::vector<std::string> literalAlternatives(const Site& site, const Index& index);
// The parameter-tuning baseline's values of a literal site: a floating literal at x0.5, x0.75,
// x0.9, x1.1, x1.25, x1.5 and x2; an integer literal +1 and -1 (never below 0).
std::vector<std::string> sweepValues(const Site& site);

// How random edits are drawn.
struct MutationWeights {
  double remove = 1, insert = 1, replace = 1;  // per edit type
  double literal = 0, op = 0;                  // site edits (0: none, as before they existed)
  std::map<std::string, double> pipeline;      // per pipeline of the target; missing = 1
  // Share of the draws of targets and sites aimed at hot code, in [0, 1]: drawn in proportion
  // to the cost of their line in the reference (the Mutator's heat), the rest uniformly (0: no
  // heat, the draws of a search without it, bit for bit).
  double hot = 0;
};

// Where the reference spends its work: file (as the index names it) -> line -> cost.
using LineHeat = std::map<std::string, std::map<int, double>>;

// Each statement's heat: the work done while it runs, as a profiler's inclusive cost: the cost
// of its lines (its nested statements included) plus, for every function of the index its text
// calls (the function's name followed by '('), that function's inclusive cost (its body's lines
// and its own callees', each function once). A call statement of the per-frame algorithm is as
// hot as the kernel it calls, a constant passed to that kernel too; a condition (an if's, a
// loop's, a for's init or increment) is as hot as the statement it decides for.
std::map<std::string, double> statementHeat(const Index& index, const LineHeat& lines);

// A deterministic generator with a portable bounded draw (the standard distributions are
// implementation-defined, and a search must replay exactly).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t next() { return engine_(); }
  std::size_t below(std::size_t n);  // uniform in [0, n)
  double unit();                     // uniform in [0, 1)
  std::string state() const;         // for storing and restoring mid-search
  void restore(const std::string& state);

 private:
  std::mt19937_64 engine_;
};

class Mutator {
 public:
  // `heat` aims weights.hot of the draws: statements by statementHeat, a site as its
  // statement (no heat, or weights.hot 0: uniform draws).
  Mutator(const Index& index, MutationWeights weights = {}, const LineHeat& heat = {});
  // One random edit that the scope rules allow; throws kfgi::Error if none can be found.
  Edit randomEdit(Rng& rng) const;
  // parent + one random edit that brings no name into a scope where another of parent's edits
  // brings it too (each would fit alone; together they redeclare it).
  Patch mutate(const Patch& parent, Rng& rng) const;
  // `edits` mutations of the empty patch, in linear time: the patch mutate would give applied
  // `edits` times, from the same generator state.
  Patch randomPatch(std::size_t edits, Rng& rng) const;
  // a's edits then b's, less b's edits that would redeclare a name one of the kept edits brings
  // into the same scope, and less those that make a change the child already makes
  // (sameChange); then cut to the length bound (setLengthBound).
  Patch crossover(const Patch& a, const Patch& b) const;
  // Bounds the patches mutate and crossover make to `kept` + `maxEdits` edits (0: no bound),
  // whose first `kept` (a base patch's) are never dropped: a mutation of a patch at the bound
  // drops one of its other edits at random before it adds one.
  void setLengthBound(std::size_t kept, std::size_t maxEdits) {
    kept_ = kept;
    maxEdits_ = maxEdits;
  }
  // Whether `e` makes a change an edit of `p` already makes: the same edit, or an edit of a
  // statement or site that one of p's already deletes, replaces or rewrites (only the first of
  // those can apply; the splicer skips the rest).
  static bool sameChange(const Patch& p, const Edit& e);
  bool redeclares(const Patch& p, const Edit& e) const;  // the clash mutate and crossover avoid
  // p less one of its own edits (not the first `kept`), drawn at random; p when it has none.
  Patch withoutOne(const Patch& p, Rng& rng) const;
  // The sweep's single edits of the given kinds (Literal, Operator, Delete, Replace), in the
  // pipelines of positive weight: every literal site at each of its sweepValues, every operator
  // site at each other operator of its class, every statement the rules let go deleted, every
  // condition (cond and for_cond slots; no other statement) replaced by each other condition of
  // its slot the rules allow and whose text differs; the hottest first (their statement's
  // inclusive cost in the heat the Mutator was given), then in index order, literals before
  // operators before deletions before replacements at equal heat. A site that `base` already gives
  // a value is swept around the base's value (a staged search retunes what an earlier stage tuned),
  // never back to the original. Left out, as the splicer would skip them and the single be the
  // base again: edits inside a statement the base deletes or replaces (that statement's own
  // included), and deleting or replacing a statement that holds a site the base rewrote.
  std::vector<Edit> sweepEdits(const Patch& base = {},
                               const std::vector<Edit::Kind>& kinds = {Edit::Kind::Literal}) const;
  // p with e: e appended, or, when p already gives e's literal or operator site a value (the
  // first such edit, the one that applies), that edit's value replaced by e's.
  static Patch withEdit(const Patch& p, const Edit& e);

 private:
  const Statement& pickTarget(Rng& rng) const;
  bool siteEdit(Edit::Kind kind, Rng& rng, Edit& out) const;
  const Index& index_;
  LineHeat heat_;
  std::size_t kept_ = 0, maxEdits_ = 0;
  EditRules rules_;
  MutationWeights weights_;
  std::vector<double> cumulativeTargetWeight_;
  std::map<Slot, std::vector<const Statement*>> bySlot_;
  // Literal and operator sites with their cumulative pipeline weights.
  std::vector<const Site*> literals_, operators_;
  std::vector<double> literalWeight_, operatorWeight_;
};

}  // namespace kfgi
