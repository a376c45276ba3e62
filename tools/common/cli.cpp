#include "cli.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace kfgi::cli {

std::optional<int> parse(CLI::App& app, const std::string& tool, int argc, char** argv,
                         const std::function<void()>& validate) {
  try {
    app.parse(argc, argv);
    if (validate) validate();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << tool << ": " << e.what() << " (see " << tool << " --help)\n";
    return 2;
  }
  return std::nullopt;
}

int fail(const std::string& tool, const std::exception& e) {
  std::cerr << tool << ": " << e.what() << "\n";
  return 1;
}

CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const char* s = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(s, &end);
        if (end != s && !std::isfinite(v))
          return "'" + text + "' is not a finite number (nan and inf mean no threshold)";
        return {};
      },
      "FINITE", "finite");
}

CLI::Option* addMinGain(CLI::App& app, double& minGain, const std::string& context) {
  return app
      .add_option("--min-gain", minGain,
                  context +
                      "the smallest time gain (%) confirmed: its interval must lie above it "
                      "(below its negative: slower); the default lies just above the largest "
                      "lower bound that programs identical to the reference reached on a quiet "
                      "machine (+0.32 %)")
      ->check(finiteNumber())
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
}

std::string defaultDatabase(const TargetConfig& cfg) {
  return (std::filesystem::path(cfg.root) / "mutation-db" / (cfg.name + ".sqlite")).string();
}

}  // namespace kfgi::cli
