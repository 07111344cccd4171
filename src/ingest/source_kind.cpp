// The table of source kinds; see source_kind.hpp.
#include "ingest/source_kind.hpp"

#include <array>

#include "common/kind_table.hpp"
#include "ingest/can_source.hpp"
#include "ingest/dis_source.hpp"
#include "ingest/log_source.hpp"
#include "ingest/modbus_source.hpp"
#include "ingest/signalk_source.hpp"
#include "ingest/udp_source.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

namespace {

/// The kinds of this module: one line each.
std::span<const SourceKind* const> builtin_kinds() {
    static const std::array<const SourceKind*, 9> kinds = {
        &udp_source_kind(),  &can_source_kind(),        &candump_source_kind(),
        &file_source_kind(), &modbus_tcp_source_kind(), &modbus_rtu_source_kind(),
        &dis_source_kind(),  &signalk_source_kind(),    &signalks_source_kind()};
    return kinds;
}

}  // namespace

std::vector<const SourceKind*> source_kinds() {
    return common::KindTable<SourceKind>::all(builtin_kinds());
}

bool register_source_kind(const SourceKind* kind) {
    return common::KindTable<SourceKind>::add(builtin_kinds(), kind);
}

common::SetupResult<const SourceKind*> find_source_kind(std::string_view uri) {
    return common::KindTable<SourceKind>::find(builtin_kinds(), uri::scheme_of(uri), uri,
                                               "sources");
}

}  // namespace wake::ingest
