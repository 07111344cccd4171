// wake-births-positions RECORDING OUT.json: the reference the page's own decoding is compared
// with (web/test/births.test.mjs). A births stream as recorded (delimited ServerMessages, as on
// the socket) goes through the C++ client library's LiveSet; at the recording's last tick every
// live particle's position (client::position_at, the wire's float32 formula) is written with
// its vessel and emitter as JSON: {"tick", "step_s", "particles": [{"vessel", "emitter", "x",
// "y", "z"}]}.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "stream/client/births.hpp"
#include "stream/client/live_set.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: wake-births-positions RECORDING OUT.json\n");
        return 2;
    }
    std::ifstream in{argv[1], std::ios::binary};
    const std::string bytes{std::istreambuf_iterator<char>{in}, {}};
    if (bytes.empty()) {
        std::fprintf(stderr, "wake-births-positions: cannot read %s\n", argv[1]);
        return 1;
    }
    wake::stream::FrameReader reader{wake::stream::max_server_message_bytes};
    const auto space = reader.prepare(bytes.size());
    std::copy(bytes.begin(), bytes.end(), space.begin());
    reader.commit(bytes.size());
    wake::client::LiveSet live;
    std::size_t messages = 0;
    for (;;) {
        const auto next = reader.next();
        if (next.status != wake::stream::FrameReader::Status::message) break;
        wake::v1::ServerMessage m;
        if (!m.ParseFromArray(next.body.data(), static_cast<int>(next.body.size()))) {
            std::fprintf(stderr, "wake-births-positions: message %zu does not parse\n", messages);
            return 1;
        }
        ++messages;
        if (m.has_fleet()) live.take(m.fleet());
        if (m.has_births()) (void)live.take(m.births());
    }
    if (!live.in_step()) {
        std::fprintf(stderr, "wake-births-positions: the recording's births are not in step\n");
        return 1;
    }
    nlohmann::ordered_json out;
    out["tick"] = live.tick();
    out["step_s"] = live.step_s();
    nlohmann::ordered_json particles = nlohmann::ordered_json::array();
    const auto step = static_cast<float>(live.step_s());
    for (const auto& v : live.vessels()) {
        for (int e = 0; e < wake::client::emitter_count; ++e) {
            for (const wake::client::Particle& p : v.particles[static_cast<std::size_t>(e)]) {
                if (!p.alive(live.tick())) continue;
                const wake::client::Position at = wake::client::position_at(p, live.tick(), step);
                particles.push_back(
                    {{"vessel", v.key}, {"emitter", e}, {"x", at.x}, {"y", at.y}, {"z", at.z}});
            }
        }
    }
    out["particles"] = std::move(particles);
    std::ofstream{argv[2]} << out.dump() << '\n';
    std::printf("wake-births-positions: %zu messages, tick %llu, %zu particles\n", messages,
                static_cast<unsigned long long>(live.tick()), out["particles"].size());
    return 0;
}
