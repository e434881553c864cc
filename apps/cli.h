// What the three tools share on their command lines (CLI11): --help on every
// subcommand with units and defaults, --version, --key=value and --key value,
// one line for every error and the same exit codes (docs/FILES.md "Command lines").
#pragma once

#include <cmath>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace graspdb::apps {

// Exit codes of every tool.
inline constexpr int kExitOk = 0;
inline constexpr int kExitNegative = 1;  // a valid answer that is "no": no feasible pick, artifacts differ
inline constexpr int kExitError = 2;     // bad input, bad option, or a failure; one line on stderr

// A user-facing failure of a tool: its message is the one line printed.
class Failure : public std::runtime_error {
 public:
  explicit Failure(const std::string& message) : std::runtime_error(message) {}
};

// A number in [lo, hi] (`unit` for the help text, e.g. "m"); the open ends
// of (0, hi] are written with `lo_open`.
inline CLI::Validator NumberIn(double lo, double hi, const std::string& unit, bool lo_open = false) {
  auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  const std::string range = (lo_open ? "(" : "[") + text(lo) + ", " + text(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != '\0' || !std::isfinite(v)) return "expects a number, got '" + value + "'";
        if (v < lo || v > hi || (lo_open && v == lo)) return "expects a number in " + range + ", got '" + value + "'";
        return "";
      },
      range);
}

// A whole number in [lo, hi].
inline CLI::Validator WholeNumberIn(double lo, double hi) {
  auto text = [](double v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(0) << v;
    return s.str();
  };
  const std::string range = "[" + text(lo) + ", " + text(hi) + "]";
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != '\0' || !std::isfinite(v) || v != std::floor(v))
          return "expects a whole number, got '" + value + "'";
        if (v < lo || v > hi) return "expects a whole number in " + range + ", got '" + value + "'";
        return "";
      },
      "whole number in " + range);
}

// One of `choices` ("on", "off"), named in the help and in the error.
inline CLI::Validator OneOf(const std::vector<std::string>& choices) {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : "|") + c;
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        for (const std::string& c : choices)
          if (value == c) return "";
        return "expects " + list + ", got '" + value + "'";
      },
      list);
}

// One of an enum's names (the kXNames array beside the enum).
template <std::size_t N>
CLI::Validator OneOf(const char* const (&names)[N]) {
  return OneOf(std::vector<std::string>(std::begin(names), std::end(names)));
}

// The tool's application: --version, defaults shown in every --help, the
// exit codes under it, and a subcommand required.
inline void SetUpApp(CLI::App* app, const std::string& version, const std::string& exit_codes) {
  app->set_version_flag("--version", version);
  app->option_defaults()->always_capture_default();
  app->require_subcommand(1);
  app->footer("Exit status: " + exit_codes);
}

// The subcommand being parsed when an error came (for "see ... --help").
inline std::string HelpHint(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* sub : app.get_subcommands()) path += " " + sub->get_name();
  return "see " + path + " --help";
}

// Parses the command line, then runs `command`. A parse error, a bad value
// or a Failure (or `UserError`, the library's own error type) is one line
// "TOOL: message" on stderr and exit code 2; --help and --version print to
// stdout and exit 0.
template <class UserError = Failure>
int RunTool(CLI::App& app, int argc, char** argv, const std::function<int()>& command) {
  const std::string tool = app.get_name();
  // An unknown first word is an unknown command, not a missing one.
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::cerr << tool << ": unknown command '" << argv[1] << "' (see " << tool << " --help)\n";
    return kExitError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    for (char& c : message)
      if (c == '\n') c = ' ';
    std::cerr << tool << ": " << message << " (" << HelpHint(app) << ")\n";
    return kExitError;
  }
  try {
    return command();
  } catch (const std::exception& e) {
    const bool expected = dynamic_cast<const UserError*>(&e) || dynamic_cast<const Failure*>(&e);
    std::cerr << tool << (expected ? ": " : ": internal error: ") << e.what() << "\n";
  }
  return kExitError;
}

}  // namespace graspdb::apps
