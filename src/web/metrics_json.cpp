// Prometheus text → JSON; see metrics_json.hpp and
// https://prometheus.io/docs/instrumenting/exposition_formats/ (the text format).
#include "web/metrics_json.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace wake::web {

namespace {

using nlohmann::json;

struct Sample {
    std::string name;
    std::vector<std::pair<std::string, std::string>> labels;
    double value = 0.0;
};

/// `name{a="x",b="y"} value`: false if the line is not one.
bool parse_sample(std::string_view line, Sample& s) {
    std::size_t i = 0;
    while (i < line.size() && line[i] != '{' && line[i] != ' ') ++i;
    s.name.assign(line.substr(0, i));
    s.labels.clear();
    if (s.name.empty()) return false;
    if (i < line.size() && line[i] == '{') {
        ++i;
        while (i < line.size() && line[i] != '}') {
            const std::size_t eq = line.find('=', i);
            if (eq == std::string_view::npos || eq + 1 >= line.size() || line[eq + 1] != '"') {
                return false;
            }
            std::string key{line.substr(i, eq - i)};
            std::string value;
            std::size_t j = eq + 2;
            for (; j < line.size() && line[j] != '"'; ++j) {
                if (line[j] == '\\' && j + 1 < line.size()) {
                    ++j;
                    value.push_back(line[j] == 'n' ? '\n' : line[j]);
                } else {
                    value.push_back(line[j]);
                }
            }
            if (j >= line.size()) return false;
            s.labels.emplace_back(std::move(key), std::move(value));
            i = j + 1;
            if (i < line.size() && line[i] == ',') ++i;
        }
        if (i >= line.size()) return false;
        ++i;  // '}'
    }
    while (i < line.size() && line[i] == ' ') ++i;
    const std::string number{line.substr(i)};
    char* end = nullptr;
    s.value = std::strtod(number.c_str(), &end);
    return end != number.c_str();
}

json value_of(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

template <typename F>
void each_line(std::string_view text, F&& f) {
    while (!text.empty()) {
        const std::size_t nl = text.find('\n');
        f(text.substr(0, nl));
        if (nl == std::string_view::npos) break;
        text.remove_prefix(nl + 1);
    }
}

}  // namespace

std::string metrics_json(std::string_view prometheus_text) {
    json families = json::array();
    std::map<std::string, std::size_t, std::less<>> index;
    const auto family = [&](std::string_view name) -> json& {
        const auto it = index.find(name);
        if (it != index.end()) return families[it->second];
        index.emplace(std::string{name}, families.size());
        families.push_back(
            {{"name", name}, {"type", ""}, {"help", ""}, {"samples", json::array()}});
        return families.back();
    };
    std::string current;
    Sample s;
    each_line(prometheus_text, [&](std::string_view line) {
        if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) {
            const bool help = line[2] == 'H';
            line.remove_prefix(7);
            const std::size_t sp = line.find(' ');
            const std::string_view name = line.substr(0, sp);
            current.assign(name);
            family(name)[help ? "help" : "type"] =
                sp == std::string_view::npos ? std::string{} : std::string{line.substr(sp + 1)};
            return;
        }
        if (line.empty() || line[0] == '#' || !parse_sample(line, s)) return;
        json labels = json::object();
        for (const auto& [k, v] : s.labels) labels[k] = v;
        // A histogram's _bucket, _sum and _count belong to the family declared before them.
        json& f =
            !current.empty() && s.name.rfind(current, 0) == 0 ? family(current) : family(s.name);
        f["samples"].push_back(
            {{"name", s.name}, {"labels", std::move(labels)}, {"value", value_of(s.value)}});
    });
    return json{{"families", std::move(families)}}.dump();
}

std::string sources_json(std::string_view prometheus_text) {
    json sources = json::array();
    std::map<std::string, std::size_t, std::less<>> index;
    Sample s;
    each_line(prometheus_text, [&](std::string_view line) {
        if (line.empty() || line[0] == '#' || !parse_sample(line, s)) return;
        const std::string* uri = nullptr;
        const std::string* state = nullptr;
        for (const auto& [k, v] : s.labels) {
            if (k == "source") uri = &v;
            if (k == "state") state = &v;
        }
        if (uri == nullptr) return;
        auto it = index.find(*uri);
        if (it == index.end()) {
            it = index.emplace(*uri, sources.size()).first;
            sources.push_back({{"uri", *uri}, {"metrics", json::object()}});
        }
        json& src = sources[it->second];
        if (s.name == "wake_source_up") {
            src["up"] = s.value == 1.0;
        } else if (s.name == "wake_source_state") {
            if (state != nullptr && s.value == 1.0) src["state"] = *state;
        } else if (s.labels.size() == 1) {
            src["metrics"][s.name] = value_of(s.value);
        }
    });
    return json{{"sources", std::move(sources)}}.dump();
}

}  // namespace wake::web
