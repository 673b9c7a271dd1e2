// Command-line parsing shared by vkisect's tools (vkisect, vkisect-bench,
// vkisect-view, vkisect-accuracy), which all use CLI11 and exit 0 on success,
// 1 on an error and 2 on bad usage. Header-only: the tools link CLI11, the
// rest of vkisect_tools_common does not.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>

namespace vkisect::tools {

// The exit status for bad usage, in every tool and subcommand.
inline constexpr int usage_error_status = 2;

// Parses argc/argv into `app`. Returns nothing when the tool should go on;
// otherwise the status to exit with: 0 after --help or --version (CLI11 has
// printed them on stdout), usage_error_status for every other
// CLI::ParseError (a missing or unknown subcommand, argument or option, a
// value its check refuses), whose message and hint CLI11 has printed on
// stderr. CLI11's own exit codes (105, 106, ...) never leave the tool.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv)
{
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : usage_error_status;
    }
    return std::nullopt;
}

} // namespace vkisect::tools
