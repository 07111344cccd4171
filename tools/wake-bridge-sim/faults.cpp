// Fault injection; see faults.hpp.
#include "faults.hpp"

#include <charconv>
#include <cmath>

namespace wake::bridge_sim {

common::SetupResult<FaultSpecItems> split_fault_spec(std::string_view spec, std::string_view form) {
    FaultSpecItems items;
    while (!spec.empty()) {
        const std::size_t comma = spec.find(',');
        const std::string_view item = spec.substr(0, comma);
        spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
        const std::size_t eq = item.find('=');
        if (eq == std::string_view::npos) {
            return common::SetupError{"expected " + std::string(form) + ", got '" +
                                      std::string(item) + "'"};
        }
        items.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
    return items;
}

common::SetupResult<double> parse_probability(std::string_view name, std::string_view text) {
    // from_chars: locale-independent, and it reports where the number stopped.
    double p = -1.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), p);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size() ||
        !std::isfinite(p) || p < 0.0 || p > 1.0) {
        return common::SetupError{"'" + std::string(name) +
                                  "' needs a probability in [0, 1], got '" + std::string(text) +
                                  "'"};
    }
    return p;
}

common::SetupResult<FaultRates> parse_faults(std::string_view spec) {
    auto items = split_fault_spec(spec, "NAME=P");
    if (!items) return std::move(items).error();
    FaultRates rates;
    for (const auto& [name, value] : *items) {
        auto p = parse_probability(name, value);
        if (!p) return std::move(p).error();
        if (name == "drop") {
            rates.drop = *p;
        } else if (name == "corrupt") {
            rates.corrupt = *p;
        } else if (name == "dup") {
            rates.dup = *p;
        } else if (name == "reorder") {
            rates.reorder = *p;
        } else {
            return common::SetupError{"unknown fault '" + std::string(name) +
                                      "' (drop, corrupt, dup, reorder)"};
        }
    }
    return rates;
}

bool chance(model::Rng& rng, double p) noexcept {
    if (p <= 0.0) return false;  // no draw: a rate of 0 leaves the other faults' pattern alone
    const double u = static_cast<double>(rng.next_u32()) * 0x1.0p-32;
    return u < p;
}

void corrupt_item(std::string& item, std::uint32_t pick) noexcept {
    if (item.empty()) return;
    const std::size_t star = item.rfind('*');
    if ((item.front() == '$' || item.front() == '!') && star != std::string::npos && star > 1) {
        const std::size_t at = 1 + pick % (star - 1);
        item[at] = static_cast<char>(item[at] ^ 0x01);
        return;
    }
    const std::size_t at = pick % item.size();
    item[at] = static_cast<char>(item[at] ^ 0x01);
}

std::vector<std::string> FaultInjector::apply(std::vector<std::string> items) {
    counts_.offered += items.size();
    if (!rates_.any()) {
        counts_.sent += items.size();
        return items;
    }
    std::vector<std::string> out;
    out.reserve(items.size() * 2);
    for (std::string& item : items) {
        if (chance(rng_, rates_.drop)) {
            ++counts_.dropped;
            continue;
        }
        if (chance(rng_, rates_.corrupt)) {
            corrupt_item(item, rng_.next_u32());
            ++counts_.corrupted;
        }
        const bool twice = chance(rng_, rates_.dup);
        out.push_back(std::move(item));
        if (twice) {
            out.push_back(out.back());
            ++counts_.duplicated;
        }
    }
    // Swaps of neighbours, each item taking part in at most one, so a swap is never undone.
    for (std::size_t i = 0; i + 1 < out.size(); ++i) {
        if (chance(rng_, rates_.reorder)) {
            std::swap(out[i], out[i + 1]);
            ++counts_.reordered;
            ++i;
        }
    }
    counts_.sent += out.size();
    return out;
}

}  // namespace wake::bridge_sim
