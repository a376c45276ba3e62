#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "kfgi/error.h"
#include "kfgi/indexer.h"
#include "kfgi/patch.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {

// The real input: the target's kernels file.
const Index& kernels() {
  static const Index index = [] {
    IndexOptions o;
    o.paths = {KFGI_SRC "/target-kfusion/src/kernels.cpp"};
    o.extraArgs = {"-I" KFGI_SRC "/target-kfusion/include"};
    o.projectRoot = KFGI_SRC;
    o.targetName = "kfusion";
    o.functions = loadTargetConfig(KFGI_SRC "/configs/kfusion.yaml").functions;
    return indexSources(o).index;
  }();
  return index;
}

const Index& sample() {
  static const Index index = [] {
    IndexOptions o;
    o.paths = {KFGI_SRC "/test/data/index/sample.cpp"};
    o.projectRoot = KFGI_SRC "/test/data/index";
    return indexSources(o).index;
  }();
  return index;
}

const Statement& byText(const Index& index, const std::string& text,
                        const std::string& slot = "stmt") {
  for (const auto& s : index.statements) {
    if (s.text == text && toString(s.slot) == slot) return s;
  }
  throw std::runtime_error("no statement '" + text + "'");
}

// Every kind of edit, statement and site, equally likely.
MutationWeights allKinds() {
  MutationWeights w;
  w.literal = w.op = 1;
  return w;
}

const Site& siteIn(const Index& index, const std::string& statement, const std::string& text,
                   const std::string& slot = "cond") {
  const Statement& st = byText(index, statement, slot);
  for (const auto& x : index.sites) {
    if (x.statementId == st.id && x.text == text) return x;
  }
  throw std::runtime_error("no site '" + text + "' in '" + statement + "'");
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace

TEST(Patch, EmptyPatchGivesTheOriginalBytes) {
  const Variant v = applyPatch(Patch{}, kernels());
  ASSERT_EQ(v.files.size(), 1u);
  EXPECT_EQ(v.files.begin()->second, kernels().files[0].content);
  EXPECT_EQ(unifiedDiff(kernels(), v), "");
}

TEST(Patch, PrintParseRoundTripsOnThousandsOfRandomPatches) {
  const Mutator mutator(kernels(), allKinds());
  Rng rng(11);
  for (int n = 0; n < 3000; ++n) {
    Patch p;
    const int edits = 1 + static_cast<int>(rng.below(6));
    for (int k = 0; k < edits; ++k) p = mutator.mutate(p, rng);
    ASSERT_EQ(parsePatch(printPatch(p, &kernels()), "p"), p);
    ASSERT_EQ(parsePatch(printPatch(p), "p"), p);
  }
}

TEST(Patch, DiffAppliedWithGitAndPatchGivesTheSameBytes) {
  const Mutator mutator(kernels(), allKinds());
  Rng rng(5);
  // A scratch folder of its own (this test may run from any folder, the source tree too).
  const fs::path dir =
      fs::temp_directory_path() / ("kfgi-diff-property-" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string path = kernels().files[0].path;
  int checked = 0, withSkips = 0;
  for (int n = 0; n < 2000; ++n) {
    Patch p;
    const int edits = 1 + static_cast<int>(rng.below(8));
    for (int k = 0; k < edits; ++k) p = mutator.mutate(p, rng);
    const Variant v = applyPatch(p, kernels());
    withSkips += !v.skipped.empty();
    const std::string diff = unifiedDiff(kernels(), v);
    if (diff.empty()) continue;
    writeFile(dir / path, kernels().files[0].content);
    writeFile(dir / "p.diff", diff);
    // Every 10th through patch -p1, the rest through git apply.
    const std::string cmd = n % 10 == 0 ? "cd " + dir.string() + " && patch -s -p1 < p.diff"
                                        : "cd " + dir.string() + " && git apply p.diff";
    ASSERT_EQ(std::system((cmd + " >/dev/null 2>&1").c_str()), 0) << printPatch(p) << diff;
    ASSERT_EQ(readFile(dir / path), v.files.at(path)) << printPatch(p) << diff;
    ++checked;
  }
  fs::remove_all(dir);
  EXPECT_GT(checked, 1800);
  EXPECT_GT(withSkips, 10);  // the conflict rule was exercised
}

// The diff is a shortest edit script: with context enough for one hunk, its ' '/'-' lines give
// `before`, its ' '/'+' lines give `after`, and it changes N + M - 2 LCS lines (a textbook
// dynamic programme on small random files over a few distinct lines, many repeated).
// What each line of a variant stands for in the original: its old place when unchanged, the
// line it copies (an inserted statement), the line it changes in place, or none.
TEST(Diff, LineMapFollowsEditsThroughShiftedLines) {
  const std::string before = "a();\n  b = 1;\n  c();\nd();\n";
  // b's literal changed, c copied before d, a new line at the top.
  const std::string after = "x();\na();\n  b = 2;\n  c();\n    c();\nd();\n";
  const std::vector<int> m = lineMap(before, after);
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[1], 0);  // x(): new, no original
  EXPECT_EQ(m[2], 1);
  EXPECT_EQ(m[3], 2);  // b = 2 stands for b = 1 (changed in place)
  EXPECT_EQ(m[4], 3);
  EXPECT_EQ(m[5], 3);  // the copy of c() stands for c()
  EXPECT_EQ(m[6], 4);
  // A deleted line: the ones after it move up.
  const std::vector<int> d = lineMap(before, "a();\n  c();\nd();\n");
  EXPECT_EQ(d, (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(lineMap(before, before), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(Diff, ShortestEditScriptOnRandomFiles) {
  Rng rng(11);
  for (int trial = 0; trial < 400; ++trial) {
    auto randomLines = [&](std::size_t n) {
      std::vector<std::string> v;
      for (std::size_t i = 0; i < n; ++i) {
        std::string line(1, static_cast<char>('a' + rng.below(trial % 3 == 0 ? 2 : 6)));
        v.push_back(line + '\n');
      }
      return v;
    };
    const auto a = randomLines(rng.below(40)), b = randomLines(rng.below(40));
    std::string before, after;
    for (const auto& l : a) before += l;
    for (const auto& l : b) after += l;
    const std::string diff = unifiedDiff("f", before, after, 1000);
    std::vector<std::vector<int>> lcs(a.size() + 1, std::vector<int>(b.size() + 1, 0));
    for (std::size_t i = a.size(); i-- > 0;) {
      for (std::size_t j = b.size(); j-- > 0;) {
        lcs[i][j] = a[i] == b[j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
      }
    }
    std::istringstream in(diff);
    std::string line, gotBefore, gotAfter;
    std::size_t changed = 0;
    while (std::getline(in, line)) {
      if (line.rfind("---", 0) == 0 || line.rfind("+++", 0) == 0 || line.rfind("@@", 0) == 0)
        continue;
      const std::string text = line.substr(1) + "\n";
      if (line[0] != '+') gotBefore += text;
      if (line[0] != '-') gotAfter += text;
      changed += line[0] != ' ';
    }
    if (before == after) {
      EXPECT_EQ(diff, "");
      continue;
    }
    ASSERT_EQ(gotBefore, before) << diff;
    ASSERT_EQ(gotAfter, after) << diff;
    ASSERT_EQ(changed, a.size() + b.size() - 2 * static_cast<std::size_t>(lcs[0][0])) << diff;
  }
}

TEST(Patch, InsertionTakesTheTargetsIndentationAndDeletionItsLine) {
  const Index& s = sample();
  Patch p;
  p.edits.push_back({Edit::Kind::Insert, byText(s, "--k;").id, byText(s, "int sq;").id});
  const std::string out = applyPatch(p, s).files.at("sample.cpp");
  EXPECT_NE(out.find("  do {\n    int sq;\n    --k;\n  } while"), std::string::npos) << out;
  Patch d;
  d.edits.push_back({Edit::Kind::Delete, byText(s, "--k;").id, ""});
  const std::string del = applyPatch(d, s).files.at("sample.cpp");
  EXPECT_NE(del.find("  do {\n  } while"), std::string::npos) << del;
}

TEST(Patch, ConflictsAreSkippedNeverHalfApplied) {
  const Index& s = sample();
  const std::string loop =
      byText(
          s,
          "for (int i = 0; i < n; ++i) {\n    if (values[i] < 0) continue;\n    s += values[i];\n  }")
          .id;
  const std::string inner = byText(s, "s += values[i];").id;
  const std::string other = byText(s, "--k;").id;
  Patch p;
  p.edits.push_back({Edit::Kind::Delete, loop, ""});
  p.edits.push_back({Edit::Kind::Replace, inner, other});  // inside the deleted loop
  p.edits.push_back({Edit::Kind::Delete, loop, ""});       // already removed
  Variant v = applyPatch(p, s);
  ASSERT_EQ(v.skipped.size(), 2u);
  EXPECT_EQ(v.skipped[0].first, 1);
  EXPECT_NE(v.skipped[0].second.find("already removed or replaced"), std::string::npos);
  // Inserting into a statement and then deleting the statement around it: the deletion is skipped.
  Patch q;
  q.edits.push_back({Edit::Kind::Insert, inner, other});
  q.edits.push_back({Edit::Kind::Delete, loop, ""});
  v = applyPatch(q, s);
  ASSERT_EQ(v.skipped.size(), 1u);
  EXPECT_EQ(v.skipped[0].first, 1);
  EXPECT_NE(v.files.at("sample.cpp").find("    --k;\n    s += values[i];"), std::string::npos);
  // Insert before A, then delete A: both apply; the new statement takes A's line.
  Patch r;
  r.edits.push_back({Edit::Kind::Insert, inner, other});
  r.edits.push_back({Edit::Kind::Delete, inner, ""});
  v = applyPatch(r, s);
  EXPECT_TRUE(v.skipped.empty());
  EXPECT_NE(v.files.at("sample.cpp").find("continue;\n    --k;\n  }"), std::string::npos)
      << v.files.at("sample.cpp");
}

TEST(Patch, SameCodeSameHash) {
  const Index& s = sample();
  Patch a, b;
  a.edits.push_back({Edit::Kind::Delete, byText(s, "--k;").id, ""});
  b = a;
  b.edits.push_back({Edit::Kind::Delete, byText(s, "--k;").id, ""});  // skipped: same code
  EXPECT_EQ(applyPatch(a, s).hash, applyPatch(b, s).hash);
  EXPECT_NE(applyPatch(a, s).hash, applyPatch(Patch{}, s).hash);
}

TEST(PatchText, MalformedTextNamesTheLine) {
  auto message = [](const std::string& text) {
    try {
      parsePatch(text, "p.patch");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      message("# c\n\nmove s0123456789ab\n"),
      "p.patch:3: unknown edit 'move' (expected delete, insert, replace, literal or operator)");
  EXPECT_EQ(message("delete s0123456789ab\ninsert s0123456789ab before\n"),
            "p.patch:2: expected 'insert ID before ID'");
  EXPECT_EQ(message("replace s0123456789ab with x12\n"), "p.patch:1: 'x12' is not a statement id");
  EXPECT_EQ(message("delete\n"), "p.patch:1: expected 'delete ID'");
}

TEST(PatchText, CheckNamesUnknownStaleAndWrongSlots) {
  const Index& s = sample();
  const std::string text =
      "delete s0123456789ab\n"
      "replace " +
      byText(s, "k < 3", "cond").id + " with " + byText(s, "--k;").id +
      "\n"
      "delete " +
      byText(s, "k > 0", "cond").id +
      "\n"
      "delete s00000000beef\n";
  const auto problems =
      checkPatch(parsePatch(text, "p.patch"), s, "p.patch", [](const std::string& id) {
        return id == "s00000000beef" ? std::string("sample.cpp") : std::string();
      });
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_EQ(problems[0], "p.patch:1: delete: unknown statement s0123456789ab");
  EXPECT_NE(problems[1].find("p.patch:2: replace: wrong slot kind: stmt"), std::string::npos)
      << problems[1];
  EXPECT_NE(problems[2].find("p.patch:3: delete: a cond slot"), std::string::npos) << problems[2];
  EXPECT_NE(
      problems[3].find(
          "p.patch:4: delete: s00000000beef is stale: it is in an older version of sample.cpp"),
      std::string::npos)
      << problems[3];
}

TEST(Mutation, SeededAndRestorableAndOnlyValidEdits) {
  const Index& k = kernels();
  const Mutator mutator(k);
  Rng a(42), b(42);
  Patch pa, pb;
  for (int i = 0; i < 20; ++i) {
    pa = mutator.mutate(pa, a);
    pb = mutator.mutate(pb, b);
  }
  EXPECT_EQ(pa, pb);
  const std::string state = a.state();
  const Edit next = mutator.randomEdit(a);
  Rng c(0);
  c.restore(state);
  EXPECT_EQ(mutator.randomEdit(c), next);
  const EditRules rules(k);
  for (const Edit& e : pa.edits) {
    const Statement& t = *k.findStatement(e.target);
    if (e.kind == Edit::Kind::Delete) {
      EXPECT_TRUE(rules.canDelete(t));
    } else if (e.kind == Edit::Kind::Insert) {
      EXPECT_TRUE(rules.canInsertBefore(t, *k.findStatement(e.ingredient)));
    } else {
      EXPECT_TRUE(rules.canReplace(t, *k.findStatement(e.ingredient)));
    }
  }
  // Pipeline weights: with every pipeline but one at zero, every target is in that pipeline.
  MutationWeights w;
  for (const char* p :
       {"preprocessing", "tracking", "integration", "raycasting", "rendering", "callers"})
    w.pipeline[p] = 0;
  w.pipeline["integration"] = 1;
  const Mutator only(k, w);
  Rng r(1);
  for (int i = 0; i < 50; ++i) {
    const Edit e = only.randomEdit(r);
    EXPECT_EQ(k.findFunction(k.findStatement(e.target)->functionId)->pipeline, "integration");
  }
}

TEST(SiteEdits, LiteralAndOperatorChangeOnlyTheirToken) {
  const Index& k = kernels();
  const Site& lit = siteIn(k, "fTT < 0.8f", "0.8f");
  const Site& op = siteIn(k, "fTT < 0.8f", "<");
  EXPECT_EQ(lit.kind, "literal");
  EXPECT_EQ(lit.type, "float");
  EXPECT_EQ(op.kind, "operator");
  EXPECT_EQ(op.type, "relational");
  const std::string& src = k.files[0].content;
  EXPECT_EQ(src.substr(lit.begin, lit.end - lit.begin), "0.8f");
  Patch p;
  p.edits = {{Edit::Kind::Literal, lit.id, "0.4f"}, {Edit::Kind::Operator, op.id, "<="}};
  const Variant v = applyPatch(p, k);
  ASSERT_EQ(v.applied.size(), 2u);
  const std::string& out = v.files.begin()->second;
  std::string expected = src;
  expected.replace(lit.begin, lit.end - lit.begin, "0.4f");
  expected.replace(op.begin, op.end - op.begin, "<=");
  EXPECT_EQ(out, expected);
  EXPECT_NE(out.find("if (fTT <= 0.4f) stepSize = step;"), std::string::npos);
  const std::string text = printPatch(p, &k);
  EXPECT_NE(text.find("literal " + lit.id + " 0.4f"), std::string::npos) << text;
  EXPECT_NE(text.find("0.8f -> 0.4f in: fTT < 0.8f"), std::string::npos) << text;
  EXPECT_EQ(parsePatch(text, "p"), p);
  EXPECT_TRUE(checkPatch(p, k, "p").empty());
  // Site ids are stable: indexing the same file again gives the same ids.
  IndexOptions o;
  o.paths = {KFGI_SRC "/target-kfusion/src/kernels.cpp"};
  o.extraArgs = {"-I" KFGI_SRC "/target-kfusion/include"};
  o.projectRoot = KFGI_SRC;
  const Index again = indexSources(o).index;
  ASSERT_EQ(again.sites.size(), k.sites.size());
  for (std::size_t i = 0; i < k.sites.size(); ++i) EXPECT_EQ(again.sites[i].id, k.sites[i].id);
  std::set<std::string> ids;
  for (const auto& x : k.sites)
    EXPECT_TRUE(ids.insert(x.id).second) << "duplicate site id " << x.id;
}

TEST(SiteEdits, ConstantContextsAreNotSites) {
  const Index& k = kernels();
  // double sums[32]: an array size; short2 empty{32766, 0}: a braced initialiser.
  for (const auto& x : k.sites) {
    const Statement& st = *k.findStatement(x.statementId);
    if (st.text == "double sums[32];") ADD_FAILURE() << "array size indexed as a site";
    if (st.text.rfind("const short2 empty{", 0) == 0)
      ADD_FAILURE() << "braced initialiser indexed: " << x.text;
    EXPECT_EQ(k.files[0].content.substr(x.begin, x.end - x.begin), x.text);
  }
}

TEST(SiteEdits, ConflictsAreSkipped) {
  const Index& k = kernels();
  const Site& lit = siteIn(k, "fTT < 0.8f", "0.8f");
  const Statement& holder = byText(k, "if (fTT < 0.8f) stepSize = step;");
  Patch a;  // the statement deleted, then its literal edited: the literal edit is skipped
  a.edits = {{Edit::Kind::Delete, holder.id, ""}, {Edit::Kind::Literal, lit.id, "0.4f"}};
  Variant v = applyPatch(a, k);
  EXPECT_EQ(v.applied, std::vector<int>{0});
  ASSERT_EQ(v.skipped.size(), 1u);
  EXPECT_NE(v.skipped[0].second.find("already removed"), std::string::npos);
  Patch b;  // the literal edited, then its statement deleted: the deletion is skipped
  b.edits = {{Edit::Kind::Literal, lit.id, "0.4f"}, {Edit::Kind::Delete, holder.id, ""}};
  v = applyPatch(b, k);
  EXPECT_EQ(v.applied, std::vector<int>{0});
  Patch c;  // one site edited twice: the second is skipped
  c.edits = {{Edit::Kind::Literal, lit.id, "0.4f"}, {Edit::Kind::Literal, lit.id, "1.6f"}};
  v = applyPatch(c, k);
  EXPECT_EQ(v.applied, std::vector<int>{0});
  EXPECT_NE(v.files.begin()->second.find("fTT < 0.4f"), std::string::npos);
}

TEST(SiteEdits, CheckRefusesValuesOfAnotherTypeOrClass) {
  const Index& k = kernels();
  const Site& lit = siteIn(k, "fTT < 0.8f", "0.8f");
  const Site& op = siteIn(k, "fTT < 0.8f", "<");
  const Site* integer = nullptr;
  for (const auto& x : k.sites) {
    if (x.kind == "literal" && x.type == "int" && x.text == "1") integer = &x;
  }
  ASSERT_NE(integer, nullptr);
  auto problem = [&](Edit::Kind kind, const std::string& id, const std::string& value) {
    Patch p;
    p.edits = {{kind, id, value}};
    const auto problems = checkPatch(p, k, "p.patch");
    return problems.empty() ? std::string() : problems[0];
  };
  EXPECT_EQ(problem(Edit::Kind::Literal, lit.id, "1.5e-3f"), "");
  EXPECT_NE(problem(Edit::Kind::Literal, lit.id, "0.4").find("not of type float"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, lit.id, "1f").find("not a floating literal"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, lit.id, "x")
                .find("p.patch:1: literal: 'x' is not a floating literal"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, lit.id, "1e999f").find("out of range"), std::string::npos);
  EXPECT_EQ(problem(Edit::Kind::Literal, integer->id, "7"), "");
  EXPECT_NE(problem(Edit::Kind::Literal, integer->id, "-1").find("not a decimal integer"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, integer->id, "010").find("not a decimal integer"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, integer->id, "2147483648").find("does not fit int"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, integer->id, "3u").find("not of type int"),
            std::string::npos);
  EXPECT_EQ(problem(Edit::Kind::Operator, op.id, ">="), "");
  EXPECT_NE(problem(Edit::Kind::Operator, op.id, "+")
                .find("not in the class of < (relational: < <= > >=)"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Operator, lit.id, "<").find("unknown operator site"),
            std::string::npos);
  EXPECT_NE(problem(Edit::Kind::Literal, "l000000000000", "1.0f")
                .find("unknown literal site l000000000000"),
            std::string::npos);
  // The text form refuses a site id of the wrong kind and a missing value, naming the line.
  EXPECT_THROW(parsePatch("literal " + op.id + " 0.4f\n", "p"), Error);
  EXPECT_THROW(parsePatch("operator " + op.id + "\n", "p"), Error);
  try {
    parsePatch("\nliteral " + lit.id + "\n", "x.patch");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.patch:2: expected 'literal ID LITERAL'"),
              std::string::npos)
        << e.what();
  }
}

TEST(SiteEdits, AlternativesAreScaledOrFromTheSameFunctionAndNeverTheSame) {
  const Index& k = kernels();
  const Site& lit = siteIn(k, "fTT < 0.8f", "0.8f");
  const auto alt = literalAlternatives(lit, k);
  EXPECT_NE(std::find(alt.begin(), alt.end(), "0.4f"), alt.end());
  EXPECT_NE(std::find(alt.begin(), alt.end(), "1.6f"), alt.end());
  EXPECT_NE(std::find(alt.begin(), alt.end(), "0.6f"), alt.end());  // finer steps: x0.75, x1.5
  EXPECT_NE(std::find(alt.begin(), alt.end(), "1.2f"), alt.end());
  EXPECT_NE(std::find(alt.begin(), alt.end(), "1.0f"), alt.end());  // marchRay's 1.0f
  for (const Site& x : k.sites) {
    if (x.kind != "literal") continue;
    for (const auto& value : literalAlternatives(x, k)) {
      EXPECT_EQ(literalProblem(value, x.type), "") << x.text << " -> " << value;
      EXPECT_NE(value, x.text);
    }
  }
  const Site* zero = nullptr;
  for (const auto& x : k.sites) {
    if (x.kind == "literal" && x.type == "int" && x.text == "0") zero = &x;
  }
  ASSERT_NE(zero, nullptr);
  const auto z = literalAlternatives(*zero, k);
  EXPECT_NE(std::find(z.begin(), z.end(), "1"), z.end());
  EXPECT_EQ(std::find(z.begin(), z.end(), "-1"), z.end());
}

TEST(SiteEdits, MutationDrawsThemByWeightAndThePatchChecks) {
  const Index& k = kernels();
  MutationWeights w;
  w.remove = w.insert = w.replace = 0;
  w.literal = 1;
  w.op = 1;
  const Mutator sitesOnly(k, w);
  Rng rng(3);
  int literals = 0, operators = 0;
  Patch p;
  for (int i = 0; i < 400; ++i) {
    const Edit e = sitesOnly.randomEdit(rng);
    ASSERT_TRUE(isSiteEdit(e.kind));
    (e.kind == Edit::Kind::Literal ? literals : operators)++;
    p.edits.push_back(e);
  }
  EXPECT_GT(literals, 150);
  EXPECT_GT(operators, 150);
  EXPECT_TRUE(checkPatch(p, k, "p").empty());
  // With the default weights (no site edits) the draws are those of the statement-only search.
  const Mutator plain(k), zeroSites(k, MutationWeights{});
  Rng a(9), b(9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(plain.randomEdit(a), zeroSites.randomEdit(b));
}

TEST(Mutation, AConditionIsAsHotAsTheStatementItDecidesFor) {
  const Index& k = kernels();
  const Statement& skip = byText(k, "if (d == 0) continue;");  // integrateKernel's inner loop
  LineHeat heat;
  heat[k.findFile(skip.fileId)->path][skip.lineBegin] = 1e6;
  const auto h = statementHeat(k, heat);
  // integrateFrame's gate: its one comparison of a line costs nothing in the reference, but it
  // decides whether the kernel runs (a sweep ranks its literal 3 with the kernel's work).
  const Statement* gate = nullptr;
  for (const auto& st : k.statements) {
    if (st.slot == Slot::Cond && st.text.find("frame <= 3") != std::string::npos) gate = &st;
  }
  ASSERT_NE(gate, nullptr);
  EXPECT_EQ(h.at(gate->parentId), 1e6);
  EXPECT_EQ(h.at(gate->id), 1e6);
  // A loop's condition weighs the loop; a condition that gates nothing costly stays cold.
  for (const auto& st : k.statements) {
    if (st.slot != Slot::Stmt && st.parentId == skip.id) {
      EXPECT_EQ(h.at(st.id), 1e6);
    }
  }
  const Statement& cold = byText(k, "if (frame % cfg_.renderingRate != 0) return false;");
  for (const auto& st : k.statements) {
    if (st.slot == Slot::Cond && st.parentId == cold.id) {
      EXPECT_EQ(h.at(st.id), 0);
    }
  }
}

TEST(Mutation, HotDrawsAimAtTheReferencesCostlyLines) {
  const Index& k = kernels();
  const Site& hotLiteral = siteIn(k, "fTT < 0.8f", "0.8f");  // in marchRay
  const std::string file = k.findFile(hotLiteral.fileId)->path;
  LineHeat heat;
  heat[file][hotLiteral.line] = 1e6;  // the one line the reference spends its work on
  // Inclusive heat: the statement on the line, those around it, and every call that reaches
  // marchRay (raycastKernel's loop, the per-frame call passing 0.75f * mu) are as hot as the line.
  const auto h = statementHeat(k, heat);
  auto startingWith = [&](const std::string& prefix) -> const Statement& {
    for (const auto& st : k.statements) {
      if (st.slot == Slot::Stmt && st.text.rfind(prefix, 0) == 0) return st;
    }
    throw std::runtime_error("no statement starting '" + prefix + "'");
  };
  EXPECT_EQ(h.at(byText(k, "if (fTT < 0.8f) stepSize = step;").id), 1e6);
  EXPECT_EQ(h.at(startingWith("for (; t < tFar; t += stepSize)").id), 1e6);
  const Statement& call = startingWith("timed(\"raycast\"");
  const Site* largeStepSite = nullptr;
  for (const auto& x : k.sites) {
    if (x.statementId == call.id && x.text == "0.75f") largeStepSite = &x;
  }
  ASSERT_NE(largeStepSite, nullptr);
  const Site& largeStep = *largeStepSite;
  EXPECT_EQ(h.at(call.id), 1e6);
  EXPECT_EQ(h.at(byText(k, "if (d == 0) continue;").id), 0);  // integrateKernel's
  MutationWeights w;
  w.literal = 1;
  w.hot = 1;
  const Mutator hot(k, w, heat);
  Rng rng(5);
  int largeStepDrawn = 0;
  for (int i = 0; i < 600; ++i) {
    const Edit e = hot.randomEdit(rng);
    const std::string statement = isSiteEdit(e.kind) ? k.findSite(e.target)->statementId : e.target;
    EXPECT_GT(h.at(statement), 0) << e.target;
    largeStepDrawn += e.target == largeStep.id;
  }
  EXPECT_GT(largeStepDrawn, 0);
  // Half the draws by heat, half uniform: the heat's share of literal edits is about half.
  w.remove = w.insert = w.replace = 0;
  w.hot = 0.5;
  const Mutator half(k, w, heat);
  int aimed = 0;
  for (int i = 0; i < 400; ++i)
    aimed += h.at(k.findSite(half.randomEdit(rng).target)->statementId) > 0;
  EXPECT_GT(aimed, 170);
  EXPECT_LT(aimed, 300);
  // weights.hot 0 ignores the heat: the draws of a Mutator without it, bit for bit.
  MutationWeights cold;
  cold.literal = 2;
  cold.op = 1;
  const Mutator withHeat(k, cold, heat), without(k, cold);
  Rng a(9), b(9);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(withHeat.randomEdit(a), without.randomEdit(b));
  w.hot = 1.5;
  EXPECT_THROW(Mutator(k, w, heat), Error);
}

TEST(Mutation, RandomPatchIsRepeatedMutation) {
  const Mutator mutator(kernels());
  for (std::uint64_t seed : {1, 2, 3}) {
    Rng a(seed), b(seed);
    Patch repeated;
    for (int i = 0; i < 300; ++i) repeated = mutator.mutate(repeated, a);
    EXPECT_EQ(printPatch(mutator.randomPatch(300, b)), printPatch(repeated));
  }
}

// From a base that gave a literal site a value, the sweep sweeps around that value (never back
// to the original text), and withEdit retunes the base's edit instead of adding a second one
// that the splicer would skip.
TEST(Mutation, SweepFromABaseRetunesItsLiterals) {
  const Index& k = kernels();
  const Mutator mutator(k);
  const Site* site = nullptr;
  for (const Site& x : k.sites)
    if (x.kind == "literal" && x.text == "0.75f") site = &x;
  ASSERT_NE(site, nullptr);
  auto valuesAt = [&](const std::vector<Edit>& edits) {
    std::vector<std::string> v;
    for (const Edit& e : edits)
      if (e.target == site->id) v.push_back(e.ingredient);
    return v;
  };
  EXPECT_EQ(valuesAt(mutator.sweepEdits()), sweepValues(*site));
  Patch base;
  base.edits = {{Edit::Kind::Delete, k.statements.front().id, ""},
                {Edit::Kind::Literal, site->id, "1.5f"}};
  const std::vector<std::string> around = valuesAt(mutator.sweepEdits(base));
  // 1.5 at x0.5 is the original 0.75f: left out; x0.75, x0.9, x1.1, x1.25, x1.5, x2 remain.
  EXPECT_EQ(around,
            (std::vector<std::string>{"1.125f", "1.35f", "1.65f", "1.875f", "2.25f", "3.0f"}))
      << ::testing::PrintToString(around);
  const Patch retuned = Mutator::withEdit(base, {Edit::Kind::Literal, site->id, "1.35f"});
  ASSERT_EQ(retuned.edits.size(), 2u);
  EXPECT_EQ(retuned.edits[1].ingredient, "1.35f");
  EXPECT_EQ(retuned.edits[0], base.edits[0]);
  const Patch added = Mutator::withEdit(base, {Edit::Kind::Delete, k.statements.back().id, ""});
  EXPECT_EQ(added.edits.size(), 3u);
}

// sweep_kinds beyond literal: every operator site at each other operator of its class (around
// the base's operator, never back to the original) and every statement the rules let go,
// deleted, merged with the literals in one order; the default sweeps literals alone.
TEST(Mutation, SweepOfOperatorsAndDeletions) {
  const Index& k = kernels();
  const Mutator mutator(k);
  const EditRules rules(k);
  auto count = [](const std::vector<Edit>& edits, Edit::Kind kind) {
    return std::count_if(edits.begin(), edits.end(), [&](const Edit& e) { return e.kind == kind; });
  };
  const std::vector<Edit> literal = mutator.sweepEdits();
  EXPECT_EQ(count(literal, Edit::Kind::Operator) + count(literal, Edit::Kind::Delete), 0);
  const std::vector<Edit> all =
      mutator.sweepEdits({}, {Edit::Kind::Literal, Edit::Kind::Operator, Edit::Kind::Delete});
  EXPECT_EQ(count(all, Edit::Kind::Literal), static_cast<long>(literal.size()));
  std::size_t operators = 0, deletable = 0;
  for (const Site& x : k.sites)
    if (x.kind == "operator" && !operatorClass(x.type).empty())
      operators += operatorClass(x.type).size() - 1;  // the class holds the site's own operator
  for (const Statement& st : k.statements) deletable += rules.canDelete(st);
  ASSERT_GT(operators, 0u);
  ASSERT_GT(deletable, 0u);
  EXPECT_EQ(count(all, Edit::Kind::Operator), static_cast<long>(operators));
  EXPECT_EQ(count(all, Edit::Kind::Delete), static_cast<long>(deletable));
  const Site* op = nullptr;
  for (const Site& x : k.sites)
    if (x.kind == "operator" && x.type == "relational") op = &x;
  ASSERT_NE(op, nullptr);
  std::set<std::string> at;
  for (const Edit& e : all)
    if (e.target == op->id) at.insert(e.ingredient);
  EXPECT_EQ(at.size(), 3u);
  EXPECT_FALSE(at.count(op->text));
  // From a base that changed the operator and deleted a statement: around the base's operator,
  // neither back to the original nor the base's own; the deleted statement not again, nor any
  // statement or site inside it, nor a statement holding the rewritten operator (the splicer
  // would skip each of those edits and the single would be the base again).
  const std::string other = *at.begin();
  Patch base;
  base.edits = {{Edit::Kind::Operator, op->id, other, 0}};
  for (const Statement& st : k.statements) {
    if (rules.canDelete(st)) {
      base.edits.push_back({Edit::Kind::Delete, st.id, "", 0});
      break;
    }
  }
  const std::vector<Edit> from =
      mutator.sweepEdits(base, {Edit::Kind::Operator, Edit::Kind::Delete});
  const Statement* gone = k.findStatement(base.edits[1].target);
  ASSERT_NE(gone, nullptr);
  auto inGone = [&](int file, unsigned b, unsigned e) {
    return file == gone->fileId && gone->begin <= b && e <= gone->end;
  };
  std::size_t blocked = 0;
  for (const Statement& st : k.statements) {
    const bool holdsOp = st.fileId == op->fileId && st.begin <= op->begin && op->end <= st.end;
    blocked += rules.canDelete(st) && (inGone(st.fileId, st.begin, st.end) || holdsOp);
  }
  ASSERT_GT(blocked, 1u);  // the deleted statement and the operator's enclosing ones at least
  std::set<std::string> around;
  for (const Edit& e : from) {
    if (e.target == op->id) around.insert(e.ingredient);
    if (e.kind == Edit::Kind::Delete) {
      const Statement* st = k.findStatement(e.target);
      ASSERT_NE(st, nullptr);
      EXPECT_FALSE(inGone(st->fileId, st->begin, st->end)) << st->text;
      EXPECT_FALSE(st->begin <= op->begin && op->end <= st->end) << st->text;
    } else {
      const Site* x = k.findSite(e.target);
      ASSERT_NE(x, nullptr);
      EXPECT_FALSE(inGone(x->fileId, x->begin, x->end)) << x->text;
    }
  }
  EXPECT_EQ(around.size(), 2u);
  EXPECT_FALSE(around.count(op->text) || around.count(other));
  EXPECT_EQ(count(from, Edit::Kind::Delete), static_cast<long>(deletable - blocked));
}

// sweep_kinds: condition: every if, loop or for condition replaced by each other condition of
// its slot that the rules allow (never by its own text), and no other statement; a condition
// the base already replaces is not swept again. On the kernels, raycastFrame's gate `frame > 2`
// can take renderFrame's `frame % cfg_.renderingRate != 0` (both read only the frame and the
// configuration) and never trackKernel's tests of its own locals.
TEST(Mutation, SweepOfConditionReplacements) {
  const Index& k = kernels();
  const Mutator mutator(k);
  const EditRules rules(k);
  const std::vector<Edit> conditions = mutator.sweepEdits({}, {Edit::Kind::Replace});
  ASSERT_FALSE(conditions.empty());
  std::size_t fits = 0;
  for (const Statement& a : k.statements) {
    if (a.slot != Slot::Cond && a.slot != Slot::ForCond) continue;
    for (const Statement& b : k.statements)
      fits += b.slot == a.slot && b.text != a.text && rules.canReplace(a, b);
  }
  EXPECT_EQ(conditions.size(), fits);
  const Statement *gate = nullptr, *render = nullptr;
  for (const Statement& st : k.statements) {
    if (st.slot == Slot::Cond && st.text == "frame > 2") gate = &st;
    if (st.slot == Slot::Cond && st.text == "frame % cfg_.renderingRate != 0") render = &st;
  }
  ASSERT_TRUE(gate && render);
  std::set<std::string> gateTakes;
  for (const Edit& e : conditions) {
    ASSERT_EQ(e.kind, Edit::Kind::Replace);
    const Statement* a = k.findStatement(e.target);
    const Statement* b = k.findStatement(e.ingredient);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->slot == Slot::Cond || a->slot == Slot::ForCond) << a->text;
    EXPECT_EQ(a->slot, b->slot);
    EXPECT_NE(a->text, b->text);
    if (a == gate) gateTakes.insert(b->text);
  }
  EXPECT_TRUE(gateTakes.count(render->text)) << ::testing::PrintToString(gateTakes);
  for (const std::string& t : gateTakes) EXPECT_EQ(t.find("row"), std::string::npos) << t;
  // Literal and condition kinds together: the literals all there, the conditions as alone.
  const std::vector<Edit> both = mutator.sweepEdits({}, {Edit::Kind::Literal, Edit::Kind::Replace});
  EXPECT_EQ(both.size(), mutator.sweepEdits().size() + conditions.size());
  Patch base;
  base.edits = {{Edit::Kind::Replace, gate->id, render->id, 0}};
  for (const Edit& e : mutator.sweepEdits(base, {Edit::Kind::Replace}))
    EXPECT_NE(e.target, gate->id);
  // Nor the gate's literal 2 and operator >: inside the replaced condition, the splicer would
  // skip them.
  std::set<std::string> gateSites;
  for (const Site& x : k.sites)
    if (x.statementId == gate->id) gateSites.insert(x.id);
  ASSERT_EQ(gateSites.size(), 2u);
  auto touchesGate = [&](const std::vector<Edit>& edits) {
    return std::any_of(edits.begin(), edits.end(),
                       [&](const Edit& e) { return gateSites.count(e.target) > 0; });
  };
  const std::vector<Edit::Kind> siteKinds{Edit::Kind::Literal, Edit::Kind::Operator};
  EXPECT_TRUE(touchesGate(mutator.sweepEdits({}, siteKinds)));
  EXPECT_FALSE(touchesGate(mutator.sweepEdits(base, siteKinds)));
}

TEST(Mutation, Crossover) {
  Patch a, b;
  a.edits = {{Edit::Kind::Delete, "s000000000001", ""}, {Edit::Kind::Delete, "s000000000002", ""}};
  b.edits = {{Edit::Kind::Delete, "s000000000003", ""}};
  const Mutator mutator(kernels());
  const Patch c = mutator.crossover(a, b);
  ASSERT_EQ(c.edits.size(), 3u);
  EXPECT_EQ(c.edits[2].target, "s000000000003");
}

// Each edit fits alone, but two that bring the same name into one scope do not compile
// ("redeclaration of 'float norm'": crossover of two parents that share an insert, seen in a
// kfusion search). crossover drops the second, mutate never draws it.
TEST(Mutation, NoTwoEditsDeclareTheSameNameInOneScope) {
  const Index& k = kernels();
  const Mutator mutator(k);
  const EditRules rules(k);
  const Statement* decl = nullptr;
  const Statement* target = nullptr;
  for (const Statement& d : k.statements) {
    if (d.declares.empty() || d.slot != Slot::Stmt) continue;
    for (const Statement& t : k.statements) {
      if (rules.canInsertBefore(t, d)) {
        decl = &d;
        target = &t;
        break;
      }
    }
    if (decl) break;
  }
  ASSERT_NE(decl, nullptr);
  Patch p;
  p.edits = {{Edit::Kind::Insert, target->id, decl->id}};
  EXPECT_TRUE(mutator.redeclares(p, p.edits[0]));
  const Patch twice = mutator.crossover(p, p);
  ASSERT_EQ(twice.edits.size(), 1u);
  EXPECT_EQ(twice.edits[0], p.edits[0]);
  // A deletion twice declares nothing, but makes the same change: the child holds it once, and
  // a replacement of the deleted statement (which the splicer would skip) is not added either;
  // an insertion before it is.
  Patch del;
  del.edits = {{Edit::Kind::Delete, target->id, ""}};
  EXPECT_EQ(mutator.crossover(del, del).edits.size(), 1u);
  Patch other;
  other.edits = {{Edit::Kind::Replace, target->id, decl->id},
                 {Edit::Kind::Insert, target->id, decl->id}};
  EXPECT_TRUE(Mutator::sameChange(del, other.edits[0]));
  EXPECT_FALSE(Mutator::sameChange(del, other.edits[1]));
  EXPECT_EQ(mutator.crossover(del, other).edits.size(), 2u);
  // The length bound: the base's edits (the first `kept`) and at most maxEdits more.
  Mutator bounded(k);
  bounded.setLengthBound(1, 1);
  Rng boundRng(7);
  Patch grown = bounded.mutate(del, boundRng);
  ASSERT_EQ(grown.edits.size(), 2u);
  for (int i = 0; i < 5; ++i) {
    grown = bounded.mutate(grown, boundRng);
    ASSERT_EQ(grown.edits.size(), 2u);
    EXPECT_EQ(grown.edits[0], del.edits[0]);  // the base's edit is never dropped
  }
  // The applied variant of the crossover has the declaration once.
  const Variant v = applyPatch(mutator.crossover(p, p), k);
  const std::string& code = v.files.begin()->second;
  std::size_t count = 0;
  for (std::size_t at = code.find(decl->text); at != std::string::npos;
       at = code.find(decl->text, at + 1))
    ++count;
  const std::string& original = k.files[0].content;
  std::size_t before = 0;
  for (std::size_t at = original.find(decl->text); at != std::string::npos;
       at = original.find(decl->text, at + 1))
    ++before;
  EXPECT_EQ(count, before + 1);
  Rng rng(11);
  for (int i = 0; i < 300; ++i) {
    const Patch child = mutator.mutate(p, rng);
    ASSERT_EQ(child.edits.size(), 2u);
    EXPECT_FALSE(mutator.redeclares(p, child.edits[1])) << printPatch(child);
  }
}
