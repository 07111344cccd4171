// Strict TOML table reading; see toml_reader.hpp.
#include "config/toml_reader.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>

namespace wake::config {

namespace {

/// A value as a person wrote it: whole numbers as integers (`1000000000`, not `1e+09`, which
/// hides whether a bound was crossed by one), others in the fewest digits that read back the
/// same (std::to_chars' shortest form).
std::string plain(double v) {
    if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e18) {
        return std::to_string(static_cast<long long>(v));
    }
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return ec == std::errc{} ? std::string(buf.data(), end) : std::string{"?"};
}

}  // namespace

TableReader::TableReader(const toml::table& table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

std::string TableReader::key_path(std::string_view key) const {
    return path_.empty() ? std::string{key} : path_ + "." + std::string{key};
}

std::uint32_t TableReader::line_of(std::string_view key) const {
    if (const toml::node* n = table_.get(key)) return n->source().begin.line;
    return table_.source().begin.line;
}

SetupError TableReader::fail(std::string_view key, const std::string& problem) {
    return fail(config_error(file_, line_of(key), key_path(key), problem));
}

SetupError TableReader::fail(SetupError problem) {
    if (!problem_) problem_ = std::move(problem);
    return *problem_;
}

SetupResult<> TableReader::status() const {
    if (problem_) return *problem_;
    return {};
}

TableReader& TableReader::number(std::string_view key, double& out, double min, double max,
                                 double scale) {
    seen_.emplace_back(key);
    const toml::node* n = table_.get(key);
    if (problem_ || n == nullptr) return *this;
    const std::optional<double> v = n->value<double>();  // integers convert too
    if (!n->is_number() || !v) {
        (void)fail(key, "expected a number");
    } else if (!std::isfinite(*v) || *v < min || *v > max) {
        (void)fail(key, "value " + plain(*v) + " outside [" + plain(min) + ", " + plain(max) + "]");
    } else {
        out = *v * scale;
    }
    return *this;
}

TableReader& TableReader::count(std::string_view key, std::uint32_t& out, std::uint32_t min,
                                std::uint32_t max) {
    seen_.emplace_back(key);
    const toml::node* n = table_.get(key);
    if (problem_ || n == nullptr) return *this;
    const auto v = n->value_exact<std::int64_t>();
    if (!v) {
        (void)fail(key, "expected an integer");
    } else if (*v < min || *v > max) {
        (void)fail(key, "value " + std::to_string(*v) + " outside [" + std::to_string(min) + ", " +
                            std::to_string(max) + "]");
    } else {
        out = static_cast<std::uint32_t>(*v);
    }
    return *this;
}

TableReader& TableReader::text(std::string_view key, std::string& out) {
    seen_.emplace_back(key);
    const toml::node* n = table_.get(key);
    if (problem_ || n == nullptr) return *this;
    if (const auto v = n->value_exact<std::string>()) {
        out = *v;
    } else {
        (void)fail(key, "expected a string");
    }
    return *this;
}

TableReader& TableReader::texts(std::string_view key, std::vector<std::string>& out) {
    seen_.emplace_back(key);
    const toml::node* n = table_.get(key);
    if (problem_ || n == nullptr) return *this;
    const toml::array* a = n->as_array();
    std::vector<std::string> read;
    if (a != nullptr) {
        for (const toml::node& e : *a) {
            const auto v = e.value_exact<std::string>();
            if (!v) break;
            read.push_back(*v);
        }
    }
    if (a == nullptr || read.size() != a->size()) {
        (void)fail(key, "expected an array of strings");
    } else {
        out = std::move(read);
    }
    return *this;
}

TableReader& TableReader::flag(std::string_view key, bool& out) {
    seen_.emplace_back(key);
    const toml::node* n = table_.get(key);
    if (problem_ || n == nullptr) return *this;
    if (const auto v = n->value_exact<bool>()) {
        out = *v;
    } else {
        (void)fail(key, "expected true or false");
    }
    return *this;
}

TableReader& TableReader::choice(std::string_view key, const std::vector<std::string_view>& allowed,
                                 std::function<void(std::size_t)> set) {
    std::string value;
    text(key, value);
    if (problem_ || !has(key)) return *this;
    const auto it = std::find(allowed.begin(), allowed.end(), value);
    if (it == allowed.end()) {
        std::string list;
        for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string{a};
        (void)fail(key, "\"" + value + "\" is not one of " + list);
    } else {
        set(static_cast<std::size_t>(it - allowed.begin()));
    }
    return *this;
}

TableReader& TableReader::table(
    std::string_view key,
    const std::function<SetupResult<>(const toml::table&, const std::string&)>& read) {
    seen_.emplace_back(key);
    const toml::node* n = table_.get(key);
    if (problem_ || n == nullptr) return *this;
    if (const toml::table* t = n->as_table()) {
        if (SetupResult<> r = read(*t, key_path(key)); !r) (void)fail(std::move(r).error());
    } else {
        (void)fail(key, "expected a table");
    }
    return *this;
}

TableReader& TableReader::known(std::string_view key) {
    seen_.emplace_back(key);
    return *this;
}

SetupResult<> TableReader::finish() {
    if (problem_) return *problem_;
    for (const auto& [key, node] : table_) {
        if (std::find(seen_.begin(), seen_.end(), key.str()) == seen_.end()) {
            return fail(
                config_error(file_, node.source().begin.line, key_path(key.str()), "unknown key"));
        }
    }
    return {};
}

SetupResult<toml::table> parse_file(const std::string& file) {
    // Opened here first: toml++ says only "File could not be opened for reading", and a file
    // that cannot be read is told apart from one that does not parse (the reload metrics).
    if (std::ifstream probe{file}; !probe) {
        return config_error(file, 0, "(file)",
                            "cannot be read: " + std::string{std::strerror(errno)},
                            SetupError::Kind::unreadable);
    }
    // toml++ reports syntax by exception (its default build); caught here, it goes no further.
    try {
        return toml::parse_file(file);
    } catch (const toml::parse_error& e) {
        const std::string path = e.source().path ? *e.source().path : file;
        return config_error(path, e.source().begin.line, "(syntax)", std::string{e.description()},
                            SetupError::Kind::syntax);
    }
}

}  // namespace wake::config
