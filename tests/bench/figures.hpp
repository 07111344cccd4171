// What the benchmarks share to turn measurements into figures: percentiles of their own
// samples, and quantiles read off waked's Prometheus histograms between two /metrics reads
// (the bucket a quantile falls in, which is as precise as a histogram can say).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace wake::bench {

/// The nearest-rank percentile of `v` (q in [0, 1]): the smallest sample with at least q of
/// them at or below it; NaN for no samples.
inline double percentile(std::vector<double> v, double q) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

/// CPU seconds (user + system) of process `pid` so far: /proc/PID/stat fields 14 and 15
/// (proc(5)), counted after the parenthesised command name, which may hold spaces.
inline double cpu_seconds(pid_t pid) {
    std::ifstream in{"/proc/" + std::to_string(pid) + "/stat"};
    const std::string text{std::istreambuf_iterator<char>{in}, {}};
    const std::size_t paren = text.rfind(')');
    if (paren == std::string::npos) return std::nan("");
    std::istringstream fields{text.substr(paren + 2)};
    std::string f;
    double ticks = 0.0;
    for (int i = 3; i <= 15 && fields >> f; ++i) {
        if (i >= 14) ticks += std::stod(f);
    }
    return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

/// The mean of `v`; NaN for no samples.
inline double mean(const std::vector<double>& v) {
    if (v.empty()) return std::nan("");
    double sum = 0.0;
    for (const double x : v) sum += x;
    return sum / static_cast<double>(v.size());
}

/// The median of `v` (the mean of the middle two for an even count); NaN for no samples.
inline double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

/// A histogram's buckets as (upper bound, cumulative count), +Inf last.
using Buckets = std::vector<std::pair<double, double>>;

/// The buckets of histogram `name` (its le="…" samples) in a /metrics body: the tick's duration
/// by default.
inline Buckets tick_histogram(const std::string& body,
                              const std::string& name = "wake_tick_duration_seconds") {
    Buckets out;
    const std::string prefix = name + "_bucket{le=\"";
    std::size_t at = 0;
    while ((at = body.find(prefix, at)) != std::string::npos) {
        at += prefix.size();
        const std::size_t quote = body.find('"', at);
        const std::string le = body.substr(at, quote - at);
        const std::size_t space = body.find(' ', quote);
        const double bound = le == "+Inf" ? INFINITY : std::stod(le);
        out.emplace_back(bound, std::stod(body.substr(space + 1, body.find('\n', space) - space)));
    }
    return out;
}

/// What was counted between two reads of one histogram, bucket by bucket (still cumulative).
inline Buckets bucket_delta(const Buckets& before, const Buckets& after) {
    Buckets out;
    for (std::size_t b = 0; b < after.size() && b < before.size(); ++b) {
        out.emplace_back(after[b].first, after[b].second - before[b].second);
    }
    return out;
}

/// The upper bound of the bucket quantile q falls in: the first whose cumulative count reaches
/// q of the whole (the +Inf bucket's); +Inf if nothing was counted.
inline double bucket_quantile(const Buckets& delta, double q) {
    const double total = delta.empty() ? 0.0 : delta.back().second;
    if (total <= 0.0) return INFINITY;
    for (const auto& [bound, count] : delta) {
        if (count >= q * total) return bound;
    }
    return INFINITY;
}

}  // namespace wake::bench
