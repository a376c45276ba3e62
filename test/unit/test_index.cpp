// lib/index: what the indexer records of a source file.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "kfgi/db.h"
#include "kfgi/edit_rules.h"
#include "kfgi/error.h"
#include "kfgi/indexer.h"
#include "sample_index.h"

namespace fs = std::filesystem;

using namespace kfgi;
using namespace kfgi::testing;

TEST(Indexer, RangesAreExactAndIncludeTheSemicolon) {
  const Index& index = sampleIndex();
  ASSERT_EQ(index.files.size(), 1u);
  const std::string& src = index.files[0].content;
  for (const auto& s : index.statements) {
    EXPECT_EQ(src.substr(s.begin, s.end - s.begin), s.text) << s.id;
    if (s.slot == Slot::Stmt && s.kind != "if" && s.kind != "for" && s.kind != "while" &&
        s.kind != "switch" && s.kind != "do") {
      EXPECT_EQ(s.text.back(), ';') << s.text;
    }
  }
  EXPECT_EQ(byText("do {\n    --k;\n  } while (k > 0);").kind, "do");
  EXPECT_EQ(byText("i < n", "for_cond").loopDepth, 0);
  EXPECT_EQ(byText("s += values[i];").loopDepth, 1);
  const Function* f = index.findFunction(byText("int s = 0;").functionId);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->kernel, "sum");
  EXPECT_EQ(f->pipeline, "compute");
}
