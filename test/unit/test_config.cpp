// lib/config: the target config as read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "kfgi/config.h"
#include "kfgi/error.h"

using namespace kfgi;

namespace {
// A scratch config path of this process, and a minimal target config there: one compile and
// link, one run, an accuracy, and `rest` (the cases and whatever else the test needs).
std::string scratchConfig(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("kfgi-" + name + "-" + std::to_string(::getpid()) + ".yaml"))
      .string();
}
void writeConfig(const std::string& path, const std::string& rest) {
  std::ofstream(path) << "target: t\nroot: .\nindex: {files: [t.cpp]}\n"
                         "build: {compile: [c++, -c, '{source}', -o, '{object}'],"
                         " link: [c++, '{object}', -o, '{binary}']}\n"
                         "run: ['{binary}']\nmetrics: {accuracy: error}\n"
                      << rest;
}
}  // namespace

// A case's role is read from its word, and a word that is none of them is refused naming the
// file, the case and the words allowed.
TEST(TargetConfig, CaseRolesReadAndAnUnknownOneRefused) {
  const std::string path = scratchConfig("target");
  const auto config = [&](const std::string& role) {
    writeConfig(path, "cases:\n  - {name: a, input: in.txt}\n  - {name: b, role: " + role +
                          ", input: in.txt}\n  - {name: c, role: full, input: in.txt}\n");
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
    EXPECT_EQ(
        std::string(e.what()),
        path + ": case 'b': role must be train, test, full, screen or validation, not 'held_out'");
  }
  // Validation cases, and how much worse their accuracy may be (0 to 100 %).
  writeConfig(
      path,
      "cases:\n  - {name: a, input: in.txt}\n  - {name: z1, role: validation, input: in.txt, "
      "args: [-z, '1']}\nvalidation: {accuracy_tolerance: 10}\n");
  const kfgi::TargetConfig v = kfgi::loadTargetConfig(path);
  EXPECT_EQ(kfgi::casesWithRole(v, kfgi::CaseRole::Validation), std::vector<std::string>{"z1"});
  EXPECT_DOUBLE_EQ(v.validationTolerance, 10);
  writeConfig(path, "cases:\n  - {name: a, input: in.txt}\nvalidation: {accuracy_tolerance: -1}\n");
  EXPECT_THROW(kfgi::loadTargetConfig(path), kfgi::Error);
  writeConfig(path, "cases:\n  - {name: a, input: in.txt}\nvalidation: {tolerance: 1}\n");
  EXPECT_THROW(kfgi::loadTargetConfig(path), kfgi::Error);
  std::filesystem::remove(path);
}

// evaluation.instruction_weights is read with cost counts, and refused without them, with an
// unknown key, or with a weight that is not a positive number, naming the file and the key.
// The config at `path` (written with `evaluation`) is refused with exactly `message`.
void expectRefused(const std::string& path, const std::string& evaluation,
                   const std::string& message) {
  try {
    loadTargetConfig(path);
    ADD_FAILURE() << "accepted: " << evaluation;
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": " + message);
  }
}

TEST(TargetConfig, MemorySettingsReadAndBadOnesRefused) {
  const std::string path = scratchConfig("memory");
  const auto config = [&](const std::string& evaluation) {
    writeConfig(path, "cases:\n  - {name: a, input: in.txt}\nevaluation: " + evaluation + "\n");
  };
  using S = TargetConfig::Memory::Simulate;
  config("{cost: counts}");
  EXPECT_EQ(loadTargetConfig(path).memory.simulate, S::None);
  config("{cost: counts, memory: {}}");  // simulate defaults to every_run
  EXPECT_TRUE(loadTargetConfig(path).memory.everyRun());
  config(
      "{cost: counts, memory: {simulate: reference, calibration_args: [--frames, '4'], "
      "miss_weights: {ll: 250}, valgrind: [/opt/vg/bin/valgrind]}}");
  const TargetConfig c = loadTargetConfig(path);
  EXPECT_TRUE(c.memory.calibrated());
  EXPECT_EQ(c.memory.calibrationArgs, (std::vector<std::string>{"--frames", "4"}));
  EXPECT_EQ(c.memory.d1Miss, 10);
  EXPECT_EQ(c.memory.llMiss, 250);
  EXPECT_EQ(c.memory.valgrind, (std::vector<std::string>{"/opt/vg/bin/valgrind"}));
  const auto refused = [&](const std::string& evaluation, const std::string& message) {
    config(evaluation);
    expectRefused(path, evaluation, message);
  };
  refused("{memory: {simulate: every_run}}",
          "'evaluation.memory' adds to counted instructions; it needs 'cost: counts'");
  refused("{cost: counts, memory: {simulate: sometimes}}",
          "'evaluation.memory.simulate' is 'sometimes'; it must be every_run, reference or none");
  refused("{cost: counts, memory: {calibration_args: [-f]}}",
          "'evaluation.memory.calibration_args' shorten the reference's simulation; they need "
          "'simulate: reference'");
  refused("{cost: counts, memory: {miss_weights: {l2: 3}}}",
          "unknown key 'evaluation.memory.miss_weights.l2' (expected one of: d1, ll)");
  refused("{cost: counts, memory: {valgrind: []}}",
          "'evaluation.memory.valgrind' must name a program");
  refused(
      "{cost: counts, memory: every_run}",
      "'evaluation.memory' must be a mapping {simulate: every_run, miss_weights: {d1: W, ll: W}}");
  std::filesystem::remove(path);
}

TEST(TargetConfig, InstructionWeightsReadAndBadOnesRefused) {
  const std::string path = scratchConfig("weights");
  const auto config = [&](const std::string& evaluation) {
    writeConfig(path, "cases:\n  - {name: a, input: in.txt}\nevaluation: " + evaluation + "\n");
  };
  config("{cost: counts}");
  EXPECT_FALSE(loadTargetConfig(path).instructionWeights.given());
  config("{cost: counts, instruction_weights: {memory: 2.5}}");
  const TargetConfig c = loadTargetConfig(path);
  EXPECT_EQ(c.instructionWeights.memory, 2.5);
  EXPECT_EQ(c.instructionWeights.divide, 1);
  const auto refused = [&](const std::string& evaluation, const std::string& message) {
    config(evaluation);
    expectRefused(path, evaluation, message);
  };
  refused("{instruction_weights: {memory: 2}}",
          "'evaluation.instruction_weights' weighs counted instructions; it needs 'cost: counts'");
  refused("{cost: counts, instruction_weights: {memory: 0}}",
          "'evaluation.instruction_weights.memory' is 0; it must be a positive number");
  refused("{cost: counts, instruction_weights: {divide: many}}",
          "'evaluation.instruction_weights.divide' must be a number");
  refused("{cost: counts, instruction_weights: 3}",
          "'evaluation.instruction_weights' must be a mapping {memory: M, divide: D}");
  std::filesystem::remove(path);
}
