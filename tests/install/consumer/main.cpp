// A render host's program built against an installed wake (find_package(wake), wake::client):
// a ServerMessage framed as the stream frames it and read back through the library's
// FrameReader. Prints "consumer ok" and exits 0 when the message comes back whole.
#include <cstdio>
#include <cstring>
#include <string>

#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"

int main() {
    wake::v1::ServerMessage sent;
    sent.mutable_fleet()->set_tick(42);
    sent.mutable_fleet()->add_vessels()->set_key("own");
    const std::string bytes = wake::stream::serialize_delimited(sent);

    wake::stream::FrameReader reader{1 << 20};
    const auto space = reader.prepare(bytes.size());
    std::memcpy(space.data(), bytes.data(), bytes.size());
    reader.commit(bytes.size());
    const auto next = reader.next();
    wake::v1::ServerMessage got;
    if (next.status != wake::stream::FrameReader::Status::message ||
        !got.ParseFromArray(next.body.data(), static_cast<int>(next.body.size())) ||
        got.fleet().tick() != 42 || got.fleet().vessels(0).key() != "own") {
        std::puts("consumer: the message did not come back");
        return 1;
    }
    std::puts("consumer ok");
    return 0;
}
