// lib/core: the words outcomes are stored as, and files and texts from outside made fit to write,
// store and show.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "kfgi/error.h"
#include "kfgi/outcome.h"
#include "kfgi/shell.h"
#include "kfgi/text_file.h"

namespace fs = std::filesystem;
using namespace kfgi;

namespace {
std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("kfgi-test-core-" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}
}  // namespace

TEST(Core, OutcomeWordsRoundTripAndAnUnknownWordIsNamed) {
  for (const Outcome o :
       {Outcome::Ok, Outcome::BuildFailed, Outcome::Timeout, Outcome::Crashed, Outcome::BadExit,
        Outcome::BadMetrics, Outcome::NotValid, Outcome::WrongOutput, Outcome::BadOutput}) {
    EXPECT_EQ(outcomeNamed(toString(o)), o) << toString(o);
  }
  EXPECT_EQ(toString(Outcome::BuildFailed), "build_failed");
  EXPECT_FALSE(outcomeNamed("exploded").has_value());
  try {
    outcomeFrom("exploded", "row 7");
    FAIL() << "an unknown outcome word was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("row 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exploded"), std::string::npos) << e.what();
  }
}

TEST(Core, ReplaceTextFileSwapsWholeAndLeavesNothingBeside) {
  const fs::path p = scratch("run.json");
  writeTextFile(p, "old bytes\n");
  replaceTextFile(p, "new bytes\n");
  EXPECT_EQ(bytesOf(p), "new bytes\n");
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().filename(), "run.json") << "left beside it: " << e.path();
  // Into a folder that is gone: an error naming the file, the old state untouched elsewhere.
  EXPECT_THROW(replaceTextFile(p.parent_path() / "no-such-dir" / "x.json", "x"), Error);
  fs::remove_all(p.parent_path());
}

TEST(Core, ShownTextEscapesControlBytesAndCutsLongText) {
  EXPECT_EQ(shownText("plain name"), "plain name");
  EXPECT_EQ(shownText("a\x1b[31mred"), "a\\x1B[31mred");  // no escape sequence reaches a terminal
  EXPECT_EQ(shownText("cr\rhere"), "cr\\rhere");
  EXPECT_EQ(shownText("two\nlines\tand a tab"), "two\nlines\tand a tab");
  EXPECT_EQ(shownText("bad \xff byte"), "bad \\xFF byte");  // as printableUtf8
  const std::string cut = shownText(std::string(100000, 'x'), 40);
  EXPECT_EQ(cut, std::string(40, 'x') + "... (100000 bytes in all)");
  EXPECT_EQ(shownText("12345", 5), "12345");
}

TEST(Core, CsvFieldsKeepEmptyFieldsButNotATrailingComma) {
  EXPECT_EQ(csvFields("a,,b"), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(csvFields("a,"), (std::vector<std::string>{"a"}));
}

TEST(Core, ShellLineKeepsEachWordWholeThroughSh) {
  EXPECT_EQ(shellQuote("plain"), "'plain'");
  EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
  // A folder with a space and a quote, made by a command line /bin/sh runs from the words.
  const fs::path dir = scratch("a dir with 'quotes' and spaces");
  const fs::path file = dir / "it's here.txt";
  const std::string line =
      shellLine({"/bin/sh", "-c", "mkdir -p \"$1\" && printf %s \"$3\" > \"$2\"", "sh",
                 dir.string(), file.string(), "$HOME `id` ;|&"});
  ASSERT_EQ(std::system(line.c_str()), 0) << line;
  EXPECT_EQ(bytesOf(file), "$HOME `id` ;|&");  // nothing expanded, nothing run
  fs::remove_all(dir.parent_path());
}
