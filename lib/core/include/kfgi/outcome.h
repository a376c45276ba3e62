// How the evaluation of a variant ended: its build, or its run on one case. Stored and shown by
// its word ("ok", "build_failed", ...): the database, the evaluations' JSON, the run folder and
// the reports use these words, so they never change.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kfgi {

enum class Outcome {
  Ok,           // built, ran, and its output and metrics were accepted
  BuildFailed,  // build_failed: did not compile or link (the first compiler error kept)
  Timeout,      // timeout: killed at the wall-clock limit
  Crashed,      // crashed: killed by a signal
  BadExit,      // bad_exit: exited non-zero, or could not start
  BadMetrics,   // bad_metrics: no metrics file, or one without a number the contract names
  NotValid,     // not_valid: the config's `valid` rule rejected the metrics (databases
                // from before the rule was the only one say too_many_untracked)
  WrongOutput,  // wrong_output: the config's `check` rejected the output
  BadOutput,    // bad_output: the reference's own output is too long to check, or the
                // check rejects it
};

const std::string& toString(Outcome outcome);
std::optional<Outcome> outcomeNamed(std::string_view word);
// The outcome `word` names; an Error naming `where` and the word when it names none.
Outcome outcomeFrom(std::string_view word, const std::string& where);

}  // namespace kfgi
