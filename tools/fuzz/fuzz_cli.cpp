// libFuzzer target: the vkisect CLI's argument parsing (tools/cli/cli_app.hpp
// through parse_command_line, as tools/cli/main.cpp runs it), without running
// a query. The input is argv after the program name, arguments separated by
// NUL bytes. Beyond the sanitizers, it checks what main relies on: the parse
// either goes on with exactly one subcommand whose checked options hold one
// of their allowed values, or asks to exit with 0 (--help, --version) or 2.
#include "cli_app.hpp"
#include "command_line.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <streambuf>
#include <string>
#include <vector>

namespace {

// Swallows what CLI11 prints (help, version, errors).
class NullBuffer : public std::streambuf {
protected:
    int overflow(int c) override { return c == traits_type::eof() ? 0 : c; }
    std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

void check(bool ok, const char* what)
{
    if (!ok) {
        std::fprintf(stderr, "fuzz_cli: %s\n", what);
        std::abort();
    }
}

bool one_of(const std::string& value, const std::vector<std::string>& allowed)
{
    return std::find(allowed.begin(), allowed.end(), value) != allowed.end();
}

// At most this many arguments; more add nothing but time.
constexpr size_t max_arguments = 64;

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    // Never destroyed: the streams flush it at exit, after static destructors.
    static NullBuffer* null = new NullBuffer;
    std::cout.rdbuf(null);
    std::cerr.rdbuf(null);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    std::vector<std::string> arguments{"vkisect"};
    const char* text = reinterpret_cast<const char*>(data);
    size_t start = 0;
    for (size_t i = 0; i <= size && arguments.size() <= max_arguments; ++i) {
        if (i == size || text[i] == '\0') {
            if (i < size || i > start) {
                arguments.emplace_back(text + start, i - start);
            }
            start = i + 1;
        }
    }
    std::vector<char*> argv;
    for (std::string& a : arguments) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);

    using namespace vkisect::tools::cli;
    // One app for many inputs, reset before each parse: constructing it
    // costs ten times the parse under the sanitizers. A new one every 4096
    // inputs: CLI11 2.1.2's App::clear leaves App::parse_order_ growing by a
    // pointer per option parsed (RELIABILITY.md). A reproduction (one input,
    // a new process) parses with a new app.
    static std::unique_ptr<CliApp> app;
    static unsigned inputs_since_new_app = 0;
    if (!app || ++inputs_since_new_app == 4096) {
        app = std::make_unique<CliApp>("0.0.0");
        inputs_since_new_app = 0;
    }
    CliApp& cli = *app;
    cli.reset();
    std::optional<int> status = vkisect::tools::parse_command_line(cli.app, int(arguments.size()), argv.data());
    if (status) {
        check(*status == 0 || *status == vkisect::tools::usage_error_status, "an exit status other than 0 or 2");
        return 0;
    }
    const int parsed = int(cli.seg2d->parsed()) + int(cli.segtri->parsed()) + int(cli.demo->parsed()) +
                       int(cli.info->parsed());
    check(parsed == 1, "a parse that goes on without exactly one subcommand");
    const std::vector<std::string> auto_gpu_cpu = {"auto", "gpu", "cpu"};
    if (cli.seg2d->parsed()) {
        check(one_of(cli.seg2d_options.mode, seg2d_modes), "seg2d: --mode not checked");
        check(one_of(cli.seg2d_options.backend, auto_gpu_cpu), "seg2d: --backend not checked");
    }
    if (cli.segtri->parsed()) {
        check(one_of(cli.segtri_options.mode, segtri_modes), "segtri: --mode not checked");
        check(one_of(cli.segtri_options.backend, auto_gpu_cpu), "segtri: --backend not checked");
        check(one_of(cli.segtri_options.accel, {"auto", "on", "off"}), "segtri: --accel not checked");
    }
    if (cli.demo->parsed()) {
        check(one_of(cli.demo_options.mode, segtri_modes), "demo: --mode not checked");
        check(one_of(cli.demo_options.backend, {"gpu", "cpu", "both"}), "demo: --backend not checked");
    }
    return 0;
}
