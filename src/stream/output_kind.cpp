// The output kind table; see output_kind.hpp.
#include "stream/output_kind.hpp"

#include <array>

#include "common/kind_table.hpp"

#include "stream/tcp_output.hpp"
#include "uri/uri.hpp"

namespace wake::stream {

namespace {

/// The kinds of this module: one line each.
std::span<const OutputKind* const> builtin_kinds() {
    static const std::array<const OutputKind*, 1> kinds = {&tcp_output_kind()};
    return kinds;
}

}  // namespace

std::vector<const OutputKind*> output_kinds() {
    return common::KindTable<OutputKind>::all(builtin_kinds());
}

bool register_output_kind(const OutputKind* kind) {
    return common::KindTable<OutputKind>::add(builtin_kinds(), kind);
}

common::SetupResult<const OutputKind*> find_output_kind(std::string_view uri) {
    const std::string_view scheme = uri::scheme_of(uri);
    const std::vector<const OutputKind*> kinds = output_kinds();
    for (const OutputKind* kind : kinds) {
        if (scheme.empty() || scheme != kind->scheme()) continue;
        common::SetupResult<> checked = kind->check_uri(uri);
        if (!checked) return std::move(checked).error();
        return kind;
    }
    std::string forms;
    for (const OutputKind* kind : kinds) {
        if (!forms.empty()) forms += ", ";
        forms += kind->form();
    }
    return common::SetupError{scheme.empty() ? "expected a URI (" + forms + ")"
                                             : "unsupported scheme '" + std::string{scheme} +
                                                   "' (outputs are " + forms + ")"};
}

}  // namespace wake::stream
