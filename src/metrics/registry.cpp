// Metric families and the text exposition; see registry.hpp.
#include "metrics/registry.hpp"

#include <cassert>
#include <charconv>
#include <cstdlib>

namespace wake::metrics {

std::string escape(std::string_view value) {
    std::string out;
    out.reserve(value.size());
    for (const char c : value) {
        if (c == '\\' || c == '"') {
            out += '\\';
            out += c;
        } else if (c == '\n') {
            out += "\\n";
        } else {
            out += c;
        }
    }
    return out;
}

void Registry::family(std::string_view name, Type type, std::string_view help) {
    if (index_.contains(std::string{name})) return;
    index_.emplace(std::string{name}, families_.size());
    families_.push_back({std::string{name}, type, std::string{help}});
}

std::size_t Registry::index_of(std::string_view name) const {
    const auto it = index_.find(std::string{name});
    // A sample of a family nobody declared is a component's bug: the text would carry it
    // without HELP or TYPE, which Prometheus takes as untyped.
    assert(it != index_.end());
    if (it == index_.end()) std::abort();
    return it->second;
}

void Samples::line(std::size_t family, std::string_view name, double value,
                   std::string_view labels) {
    std::string& out = bodies_[family];
    // printf's %.17g: every digit a double has, and the exponent form where it is shorter.
    char number[64];
    const auto end =
        std::to_chars(number, number + sizeof number, value, std::chars_format::general, 17).ptr;
    out += name;
    if (!labels.empty()) {
        out += '{';
        out += labels;
        out += '}';
    }
    out += ' ';
    out.append(number, end);
    out += '\n';
}

void Samples::add(std::string_view family, double value, std::string_view labels) {
    line(registry_.index_of(family), family, value, labels);
}

void Samples::histogram(std::string_view family, std::span<const double> bounds,
                        std::span<const std::uint64_t> counts, double sum) {
    const std::size_t f = registry_.index_of(family);
    const std::string bucket = std::string{family} + "_bucket";
    std::uint64_t cumulative = 0;
    for (std::size_t b = 0; b < bounds.size(); ++b) {
        cumulative += counts[b];
        // printf's %g, as the bounds are written (0.00025, 0.033).
        char bound[32];
        const auto end =
            std::to_chars(bound, bound + sizeof bound, bounds[b], std::chars_format::general, 6)
                .ptr;
        line(f, bucket, static_cast<double>(cumulative), "le=\"" + std::string{bound, end} + "\"");
    }
    cumulative += counts[bounds.size()];
    line(f, bucket, static_cast<double>(cumulative), "le=\"+Inf\"");
    line(f, std::string{family} + "_sum", sum, {});
    line(f, std::string{family} + "_count", static_cast<double>(cumulative), {});
}

std::string Registry::text() const {
    std::vector<std::string> bodies(families_.size());
    Samples samples{*this, bodies};
    for (const Collector& c : collectors_) c(samples);
    std::string out;
    for (std::size_t i = 0; i < families_.size(); ++i) {
        const Family& f = families_[i];
        out += "# HELP " + f.name + " " + f.help + "\n# TYPE " + f.name + " " + type_name(f.type) +
               "\n";
        out += bodies[i];
    }
    return out;
}

}  // namespace wake::metrics
