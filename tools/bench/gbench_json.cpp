#include "gbench_json.hpp"

#include "vulkan_version.hpp"

#include <vkisect/version.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

namespace vkisect::bench {
namespace {

std::string quoted(const std::string& text)
{
    std::string out = "\"";
    for (unsigned char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += static_cast<char>(c);
        } else if (c < 0x20) {
            char escape[8];
            std::snprintf(escape, sizeof escape, "\\u%04x", c);
            out += escape;
        } else {
            out += static_cast<char>(c);
        }
    }
    return out + "\"";
}

std::string number(double x)
{
    char text[40];
    std::snprintf(text, sizeof text, "%.16e", x);
    return text;
}

// One JSON object, written field by field in insertion order.
class JsonObject {
public:
    JsonObject& add(const std::string& key, const std::string& raw_value)
    {
        fields_.emplace_back(key, raw_value);
        return *this;
    }
    JsonObject& text(const std::string& key, const std::string& value) { return add(key, quoted(value)); }
    JsonObject& real(const std::string& key, double value) { return add(key, number(value)); }
    JsonObject& integer(const std::string& key, uint64_t value) { return add(key, std::to_string(value)); }
    JsonObject& boolean(const std::string& key, bool value) { return add(key, value ? "true" : "false"); }

    std::string str(const std::string& indent) const
    {
        std::string out = "{\n";
        for (size_t i = 0; i < fields_.size(); ++i) {
            out += indent + "  " + quoted(fields_[i].first) + ": " + fields_[i].second;
            out += i + 1 < fields_.size() ? ",\n" : "\n";
        }
        return out + indent + "}";
    }

private:
    std::vector<std::pair<std::string, std::string>> fields_;
};

// The figures of one repetition (or one aggregate of them).
struct Figures {
    double real_ms = 0;
    double cpu_ms = 0;
    double items_per_second = 0;
    std::optional<double> hits;
    std::optional<double> device_ms;
};

std::vector<Figures> repetition_figures(const BenchmarkRecord& r)
{
    std::vector<Figures> figures;
    for (size_t i = 0; i < r.repetitions.size(); ++i) {
        const Timing& t = r.repetitions[i];
        Figures f;
        f.real_ms = 1e3 * t.wall_seconds;
        f.cpu_ms = 1e3 * t.cpu_seconds;
        f.items_per_second = double(r.pairs) / t.wall_seconds;
        if (r.reports_hits && i < r.hits.size()) {
            f.hits = double(r.hits[i]);
        }
        if (t.device_seconds) {
            f.device_ms = 1e3 * *t.device_seconds;
        }
        figures.push_back(f);
    }
    return figures;
}

// Each field's statistic over the repetitions, on its own.
Figures aggregate(const std::vector<Figures>& reps, const std::function<double(const Spread&)>& statistic)
{
    auto over = [&](auto field) {
        std::vector<double> values;
        for (const Figures& f : reps) {
            values.push_back(field(f));
        }
        return statistic(spread_of(values));
    };
    Figures a;
    a.real_ms = over([](const Figures& f) { return f.real_ms; });
    a.cpu_ms = over([](const Figures& f) { return f.cpu_ms; });
    a.items_per_second = over([](const Figures& f) { return f.items_per_second; });
    if (reps.front().hits) {
        a.hits = over([](const Figures& f) { return *f.hits; });
    }
    if (reps.front().device_ms) {
        a.device_ms = over([](const Figures& f) { return f.device_ms.value_or(0); });
    }
    return a;
}

void add_figures(JsonObject& o, const Figures& f, uint64_t pairs)
{
    o.real("real_time", f.real_ms).real("cpu_time", f.cpu_ms).text("time_unit", "ms");
    o.real("items_per_second", f.items_per_second).real("pairs", double(pairs));
    if (f.hits) {
        o.real("hits", *f.hits);
    }
    if (f.device_ms) {
        o.real("device_time_ms", *f.device_ms);
    }
}

} // namespace

void write_gbench_json(const std::string& path, const std::vector<BenchmarkRecord>& records,
                       const MachineInfo& machine, const DeviceInfo& device, const std::string& executable)
{
    JsonObject context;
    context.text("date", machine.date).text("host_name", machine.host_name).text("executable", executable);
    context.integer("num_cpus", machine.cores).integer("mhz_per_cpu", uint64_t(machine.mhz_per_cpu + 0.5));
    context.boolean("cpu_scaling_enabled", machine.cpu_scaling_enabled).add("caches", "[]");
    std::string load_avg = "[";
    for (double load : machine.load_avg) {
        if (load_avg.size() > 1) {
            load_avg += ',';
        }
        load_avg += number(load);
    }
    context.add("load_avg", load_avg + "]");
#ifdef NDEBUG
    context.text("library_build_type", "release");
#else
    context.text("library_build_type", "debug");
#endif
    context.text("vkisect_version", std::string(version()));
    context.text("vkisect_device", device.name);
    context.text("vkisect_driver", tools::driver_and_api_text(device));

    // Family: a (kernel, backend) pair, numbered in order of appearance;
    // instance: its sizes, likewise.
    std::map<std::string, size_t> family_of;
    std::map<std::string, size_t> instances_of;
    std::vector<std::string> entries;
    for (const BenchmarkRecord& r : records) {
        const std::string family_key = r.kernel + "/" + r.backend;
        const size_t family = family_of.emplace(family_key, family_of.size()).first->second;
        const size_t instance = instances_of[family_key]++;
        const std::string name = r.name();
        auto entry = [&](const std::string& entry_name) {
            JsonObject o;
            o.text("name", entry_name).integer("family_index", family).integer("per_family_instance_index", instance);
            o.text("run_name", name);
            return o;
        };
        if (r.failed() || r.repetitions.empty()) {
            JsonObject o = entry(name);
            o.text("run_type", "iteration").integer("repetitions", r.repetitions.size()).integer("repetition_index", 0);
            o.integer("threads", 1).boolean("error_occurred", true);
            o.text("error_message", "result differs from the CPU reference: " + r.agreement.summary());
            o.integer("iterations", 0).real("real_time", 0).real("cpu_time", 0).text("time_unit", "ms");
            entries.push_back(o.str("    "));
            continue;
        }
        const std::vector<Figures> reps = repetition_figures(r);
        for (size_t i = 0; i < reps.size(); ++i) {
            JsonObject o = entry(name);
            o.text("run_type", "iteration").integer("repetitions", reps.size()).integer("repetition_index", i);
            o.integer("threads", 1).integer("iterations", 1);
            add_figures(o, reps[i], r.pairs);
            entries.push_back(o.str("    "));
        }
        const std::pair<const char*, std::function<double(const Spread&)>> statistics[] = {
            {"median", [](const Spread& s) { return s.median; }},
            {"min", [](const Spread& s) { return s.min; }},
            {"max", [](const Spread& s) { return s.max; }},
        };
        for (const auto& [statistic, pick] : statistics) {
            JsonObject o = entry(name + "_" + statistic);
            o.text("run_type", "aggregate").integer("repetitions", reps.size()).integer("threads", 1);
            o.text("aggregate_name", statistic).text("aggregate_unit", "time").integer("iterations", reps.size());
            add_figures(o, aggregate(reps, pick), r.pairs);
            entries.push_back(o.str("    "));
        }
    }

    std::string json = "{\n  \"context\": " + context.str("  ") + ",\n  \"benchmarks\": [\n";
    for (size_t i = 0; i < entries.size(); ++i) {
        json += "    " + entries[i] + (i + 1 < entries.size() ? ",\n" : "\n");
    }
    json += "  ]\n}\n";

    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) {
        throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
    }
    const bool written = std::fwrite(json.data(), 1, json.size(), file) == json.size();
    if (std::fclose(file) != 0 || !written) {
        throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
}

} // namespace vkisect::bench
