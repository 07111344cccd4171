// Metric families declared by the components that own them, and the Prometheus text of all of
// them at a scrape (https://prometheus.io/docs/instrumenting/exposition_formats/).
//
// A component declares its families once (name, type, help) and adds a collector, which writes
// its current samples at each scrape. Several components may write samples of one family (every
// source into wake_datagrams_total, the tracker into wake_rejects_total beside the sources): the
// text groups them under the family's one HELP and TYPE, families in the order first declared.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace wake::metrics {

enum class Type : std::uint8_t { counter, gauge, histogram };
[[nodiscard]] constexpr const char* type_name(Type t) noexcept {
    constexpr const char* names[] = {"counter", "gauge", "histogram"};
    return names[static_cast<std::size_t>(t)];
}

/// Counts by upper bound (`Bounds` in seconds, ascending), and their sum: a histogram's state.
/// The last count is past the last bound (+Inf).
template <const auto& Bounds>
struct Histogram {
    std::array<std::uint64_t, Bounds.size() + 1> counts{};
    double sum = 0.0;
    void add(double s) noexcept {
        sum += s;
        std::size_t b = 0;
        while (b < Bounds.size() && s > Bounds[b]) ++b;
        ++counts[b];
    }
};

/// A label value with \, " and newlines escaped.
[[nodiscard]] std::string escape(std::string_view value);

class Registry;

/// What a collector writes its samples into, during one scrape.
class Samples {
public:
    /// A sample of `family` (declared in the registry; a name it does not know is a bug),
    /// `labels` written as they are (`source="udp://…",reason="bad_checksum"`).
    void add(std::string_view family, double value, std::string_view labels = {});
    /// A histogram family's samples: cumulative `_bucket`s with `le`, `_sum`, `_count`.
    void histogram(std::string_view family, std::span<const double> bounds,
                   std::span<const std::uint64_t> counts, double sum);
    template <const auto& Bounds>
    void histogram(std::string_view family, const Histogram<Bounds>& h) {
        histogram(family, std::span<const double>{Bounds}, h.counts, h.sum);
    }

private:
    friend class Registry;
    explicit Samples(const Registry& registry, std::vector<std::string>& bodies)
        : registry_(registry), bodies_(bodies) {}
    void line(std::size_t family, std::string_view name, double value, std::string_view labels);

    const Registry& registry_;
    std::vector<std::string>& bodies_;  // per family, in declaration order
};

class Registry {
public:
    using Collector = std::function<void(Samples&)>;

    /// Declares a family. Declaring one again (a second source of a kind) is a no-op; the type
    /// and help of the first declaration stand.
    void family(std::string_view name, Type type, std::string_view help);
    /// Runs at every scrape, in the order added, on the thread that asks for text().
    void add_collector(Collector collector) { collectors_.push_back(std::move(collector)); }

    /// Every family's HELP, TYPE and samples.
    [[nodiscard]] std::string text() const;

private:
    friend class Samples;
    struct Family {
        std::string name;
        Type type;
        std::string help;
    };
    [[nodiscard]] std::size_t index_of(std::string_view name) const;

    std::vector<Family> families_;
    std::unordered_map<std::string, std::size_t> index_;
    std::vector<Collector> collectors_;
};

}  // namespace wake::metrics
