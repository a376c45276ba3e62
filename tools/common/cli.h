// What every kf-* tool does around its own work: parse its command line, turn a failure into one
// line and an exit status, and find the database a target config's tools share.
#pragma once

#include <CLI/CLI.hpp>
#include <exception>
#include <functional>
#include <optional>
#include <string>

#include "kfgi/config.h"

namespace kfgi::cli {

// Parses the first argc of argv into app, then runs validate (it may throw CLI::ValidationError).
// Returns the status the tool exits with when it should stop now: 0 after --help, 2 after a usage
// error, printed as "<tool>: <problem> (see <tool> --help)". nullopt: go on.
std::optional<int> parse(CLI::App& app, const std::string& tool, int argc, char** argv,
                         const std::function<void()>& validate = {});

// A tool's failure: prints "<tool>: <what>" on stderr and returns 1.
int fail(const std::string& tool, const std::exception& e);

// A double option's check: refuses nan and inf by name (CLI::Range lets nan through, since
// every comparison with it is false). Give it first, before a Range.
CLI::Validator finiteNumber();

// --min-gain, as every tool that judges a time gain declares it (kf-patch confirm, kf-search's
// confirmation, kf-compare's timings, kf-stats verdict): the smallest gain (%) called faster, in
// [0, 100], its default shown. `context` opens the help ("confirmation: ").
CLI::Option* addMinGain(CLI::App& app, double& minGain, const std::string& context = "");

// mutation-db/<target>.sqlite under the config's root: the database when --db is not given.
std::string defaultDatabase(const TargetConfig& cfg);

}  // namespace kfgi::cli
