// The delimited ServerMessages of one WebSocket message from the web port, for its tests and
// benchmark: the port sends whole ones only (src/web/web_transport.hpp).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "stream/wire.hpp"

namespace wake::testing {

/// Appends the bodies of `payload`'s delimited messages to `out`; false if the payload does not
/// end exactly where its last message does (a size varint too long, a message cut).
inline bool delimited_bodies(const std::string& payload, std::vector<std::string>& out) {
    stream::FrameReader reader{stream::max_server_message_bytes};
    const auto space = reader.prepare(payload.size());
    std::copy(payload.begin(), payload.end(), space.begin());
    reader.commit(payload.size());
    for (;;) {
        const auto next = reader.next();
        if (next.status == stream::FrameReader::Status::need_more) {
            return reader.buffered() == 0;
        }
        if (next.status != stream::FrameReader::Status::message) return false;
        out.emplace_back(reinterpret_cast<const char*>(next.body.data()), next.body.size());
    }
}

}  // namespace wake::testing
