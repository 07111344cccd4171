// The table behind a plug-in point (source kinds by URI scheme, output kinds): the kinds built
// into a module, then those registered at run time by what lives above it (the daemon's view)
// or by a test, each scheme at most once. Header-only.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/setup_error.hpp"

namespace wake::common {

/// `Kind` has `scheme()`, `form()` and `check_uri()`. One table per Kind, for the whole process;
/// kinds are registered at start-up, before the configuration is read and before any thread reads
/// the table.
template <class Kind>
class KindTable {
public:
    /// The built-in kinds, then the registered ones, in the order registered.
    [[nodiscard]] static std::vector<const Kind*> all(std::span<const Kind* const> builtin) {
        std::vector<const Kind*> kinds{builtin.begin(), builtin.end()};
        kinds.insert(kinds.end(), state().kinds.begin(), state().kinds.end());
        return kinds;
    }
    /// Adds `kind` (which outlives every use); false, and nothing added, if its scheme is taken
    /// by another kind. Registering a kind again is a no-op.
    static bool add(std::span<const Kind* const> builtin, const Kind* kind) {
        for (const Kind* k : all(builtin)) {
            if (k == kind) return true;
            if (k->scheme() == kind->scheme()) return false;
        }
        state().kinds.push_back(kind);
        return true;
    }

    /// The kind of `uri` (whose scheme is `scheme`, empty if it has none), with the URI checked
    /// by it; else the problem, the kinds' forms listed as what `noun` are ("sources").
    [[nodiscard]] static SetupResult<const Kind*> find(std::span<const Kind* const> builtin,
                                                       std::string_view scheme,
                                                       std::string_view uri,
                                                       std::string_view noun) {
        const std::vector<const Kind*> kinds = all(builtin);
        for (const Kind* kind : kinds) {
            if (scheme.empty() || scheme != kind->scheme()) continue;
            SetupResult<> checked = kind->check_uri(uri);
            if (!checked) return std::move(checked).error();
            return kind;
        }
        std::string forms;
        for (const Kind* kind : kinds) {
            if (!forms.empty()) forms += ", ";
            forms += kind->form();
        }
        if (scheme.empty()) return SetupError{"expected a URI (" + forms + ")"};
        return SetupError{"unsupported scheme '" + std::string{scheme} + "' (" + std::string{noun} +
                          " are " + forms + ")"};
    }

private:
    struct State {
        std::vector<const Kind*> kinds;
    };
    static State& state() {
        static State s;
        return s;
    }
};

}  // namespace wake::common
