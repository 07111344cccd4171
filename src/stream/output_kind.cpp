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
    return common::KindTable<OutputKind>::find(builtin_kinds(), uri::scheme_of(uri), uri,
                                               "outputs");
}

}  // namespace wake::stream
