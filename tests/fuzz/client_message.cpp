// Fuzz target: what the stream server does with a client's bytes: FrameReader framing with
// max_client_message_bytes, ClientMessage parsing and the server's own Subscribe check
// (wake::stream::check_subscribe, the function StreamServer's connections call). The input
// is the byte stream of one connection, fed in pieces of 1 + size % 61 bytes: a reader must
// give the same messages however TCP splits them.
#include <algorithm>
#include <span>

#include "fuzz_support.hpp"
#include "protobuf_quiet.hpp"
#include "stream/subscription.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::size_t piece_bytes = 1U + size % 61U;
    std::span<const std::uint8_t> rest{data, size};
    wake::stream::FrameReader reader{wake::stream::max_client_message_bytes};
    while (!rest.empty()) {
        const std::size_t n = std::min(piece_bytes, rest.size());
        const std::span<std::uint8_t> space = reader.prepare(n);
        std::copy_n(rest.begin(), n, space.begin());
        reader.commit(n);
        rest = rest.subspan(n);
        for (;;) {
            const wake::stream::FrameReader::Next next = reader.next();
            if (next.status == wake::stream::FrameReader::Status::need_more) break;
            if (next.status != wake::stream::FrameReader::Status::message) return 0;  // hung up
            if (next.body.size() > wake::stream::max_client_message_bytes) __builtin_trap();
            wake::v1::ClientMessage msg;
            if (!msg.ParseFromArray(next.body.data(), static_cast<int>(next.body.size()))) {
                return 0;  // unparseable: the server hangs up
            }
            if (msg.message_case() != wake::v1::ClientMessage::kSubscribe) return 0;
            const wake::stream::SubscriptionResult r =
                wake::stream::check_subscribe(msg.subscribe());
            if (!r.subscription) {
                if (r.error.empty()) __builtin_trap();  // every rejection says why
                return 0;
            }
            const wake::stream::Subscription& s = *r.subscription;
            // What the server relies on afterwards.
            if (s.encoding.resolution_m < wake::stream::min_resolution_m ||
                s.encoding.resolution_m > wake::stream::max_resolution_m ||
                !(s.max_rate_hz >= 0.0)) {
                __builtin_trap();
            }
            wake::fuzz::consume(wake::stream::describe(s));
        }
    }
    return 0;
}
