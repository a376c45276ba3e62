// lib/config: the target config as read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "kfgi/config.h"
#include "kfgi/error.h"

using namespace kfgi;

// A case's role is read from its word, and a word that is none of them is refused naming the
// file, the case and the words allowed.
TEST(TargetConfig, CaseRolesReadAndAnUnknownOneRefused) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("kfgi-target-" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  const auto config = [&](const std::string& role) {
    std::ofstream(path) << "target: t\nroot: .\nindex: {files: [t.cpp]}\n"
                           "build: {compile: [c++, -c, '{source}', -o, '{object}'],"
                           " link: [c++, '{object}', -o, '{binary}']}\n"
                           "run: ['{binary}']\nmetrics: {accuracy: error}\ncases:\n"
                           "  - {name: a, input: in.txt}\n"
                           "  - {name: b, role: "
                        << role << ", input: in.txt}\n  - {name: c, role: full, input: in.txt}\n";
  };
  config("test");
  const kfgi::TargetConfig c = kfgi::loadTargetConfig(path);
  ASSERT_EQ(c.cases.size(), 3u);
  EXPECT_EQ(c.cases[0].role, kfgi::CaseRole::Train);  // the default
  EXPECT_EQ(c.cases[1].role, kfgi::CaseRole::Test);
  EXPECT_EQ(c.cases[2].role, kfgi::CaseRole::Full);
  EXPECT_EQ(kfgi::casesWithRole(c, kfgi::CaseRole::Test), std::vector<std::string>{"b"});
  config("held_out");
  try {
    kfgi::loadTargetConfig(path);
    ADD_FAILURE() << "an unknown role was accepted";
  } catch (const kfgi::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": case 'b': role must be train, test, full or screen, not 'held_out'");
  }
  std::filesystem::remove(path);
}
