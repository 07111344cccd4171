// Decode rates of the DIS and Signal K codecs on one core (docs/performance.md, "DIS and Signal
// K"), and the two things tests/bench/dis_signalk_peers.sh needs to set them beside the peers in
// the same run: the very PDUs timed here written to a file for open-dis to decode, and a sender
// that pours them into waked's dis:// source.
//
// DIS: a set of Entity State PDUs of surface platforms, each made by codec::dis::encode from a
// state of its own (a place in the western Baltic, heading, speed, rate of turn), half of them
// DIS 7 and half DIS 6, a third dead reckoned FPW and the rest RVW (with an angular velocity),
// markings of 0 to 11 characters, one in ten with two variable parameter (articulation) records:
// what a ship simulator's ESPDUs look like. Timed over that set, round after round:
//   - decode(): PDUs/s, the figure set beside open-dis's PduFactory on the same bytes;
//   - decode() and observation_of(), as the dis:// source takes each PDU;
//   - extrapolate(), and extrapolate() with observation_of(), as the source dead reckons each
//     entity between PDUs.
// Signal K: what signalk-server 2.23 sends a client subscribed with "instant" policies (one value
// a delta: streambundle.js toDelta), in its own JSON (JSON.stringify: no spaces, the shortest
// numbers): own ship's position, courseOverGroundTrue, speedOverGround (RMC), headingTrue (HDT)
// and rateOfTurn (ROT); the same paths for 50 AIS targets (VDM); each target's static paths once
// ("" with its name, design.length, design.beam, sensors.ais.fromBow and fromCenter); and for each
// target one delta of many values, as the server sends a client without a subscription (an AIS
// type 1 report whole). Timed with one Parser, as a source holds one: deltas/s and values/s.
// Then parse_full_model() of a 300-vessel model in the form signalk-server 2.23 answers GET
// /signalk/v1/api/ (each leaf with meta, $source, timestamp, sentence): documents/s.
//
// Every figure is the count over the wall time of a timed loop of about --seconds, printed with
// the thread's CPU time beside it (CPU time is what a shared machine does not steal); the script
// pins this program to one core with taskset. No figure is compared with anything here.
//
// Run: build/release/tests/bench/wake-bench-dis-signalk [--seconds 1] [--repetitions 3]
//          [--part dis-decode ...] [--entities 400]
//      build/release/tests/bench/wake-bench-dis-signalk --write-pdus FILE    (then exits)
//      build/release/tests/bench/wake-bench-dis-signalk --send-dis HOST:PORT --rate N --seconds S
#include <CLI/CLI.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "codec/dis.hpp"
#include "codec/dis_geo.hpp"
#include "codec/signalk.hpp"

namespace {

namespace dis = wake::codec::dis;
namespace sk = wake::codec::signalk;

constexpr double pi = 3.14159265358979323846;

double thread_cpu_s() {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

/// Keeps results alive without a branch the optimiser could fold.
volatile double sink_value = 0.0;

// --- DIS ------------------------------------------------------------------------------------

/// The ESPDU set: `n` entities of one exercise, each with a state of its own; DIS 7 and 6 in
/// turn, or all of `version`.
std::vector<std::vector<std::uint8_t>> make_pdus(std::size_t n, unsigned version) {
    std::mt19937 rng{20261225};
    std::uniform_real_distribution<double> u01{0.0, 1.0};
    constexpr std::uint8_t categories[] = {1, 2, 3, 4, 5, 6, 50, 61, 81, 84};
    constexpr const char* names[] = {"",         "FERRY",      "TUG 7",      "KIEL PILOT",
                                     "TANKER 2", "CONTAINER1", "RORO ALPHA", "FV 1234"};
    std::vector<std::vector<std::uint8_t>> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        dis::EntityState s;
        s.header.version = version != 0 ? static_cast<std::uint8_t>(version)
                           : i % 2 == 0 ? dis::version_7
                                        : dis::version_6;
        s.header.exercise = 1;
        s.header.timestamp = static_cast<std::uint32_t>(i * 7919U) << 1 | 1U;  // absolute time
        s.header.status = 0;
        s.id = {10, static_cast<std::uint16_t>(1 + i % 4), static_cast<std::uint16_t>(1 + i)};
        s.force = static_cast<std::uint8_t>(1 + i % 3);
        s.type = {1,
                  3,
                  static_cast<std::uint16_t>(i % 5 == 0 ? 222 : 225),
                  categories[i % std::size(categories)],
                  static_cast<std::uint8_t>(i % 4),
                  0,
                  0};
        s.alternative_type = s.type;
        const double lat = 54.2 + 0.6 * u01(rng);
        const double lon = 10.0 + 1.2 * u01(rng);
        const double heading = 360.0 * u01(rng);
        const double speed_mps = 12.0 * u01(rng);
        s.location_m = dis::to_geocentric({lat, lon, 0.0});
        s.velocity_mps = dis::geocentric_velocity({speed_mps * std::sin(heading * pi / 180.0),
                                                   speed_mps * std::cos(heading * pi / 180.0), 0.0},
                                                  lat, lon);
        s.orientation =
            dis::euler_angles({heading, 2.0 * u01(rng) - 1.0, 4.0 * u01(rng) - 2.0}, lat, lon);
        s.appearance = i % 7 == 0 ? 0x10000U : 0U;  // some with bit 16 set, none deactivated
        if (i % 3 == 0) {
            s.dead_reckoning.algorithm = 2;  // FPW
        } else {
            s.dead_reckoning.algorithm = 4;  // RVW: a rate of turn and an acceleration
            s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.04 * u01(rng) - 0.02};
            s.dead_reckoning.linear_acceleration_mps2 = {0.01 * u01(rng), 0.01 * u01(rng), 0.0};
        }
        s.marking = names[i % std::size(names)];
        s.capabilities = 0;
        s.variable_parameters = i % 10 == 0 ? 2 : 0;
        out.push_back(dis::encode(s));
    }
    return out;
}

/// Runs `round` (one pass over `per_round` items) until `seconds` have passed, after three
/// untimed rounds; prints "NAME: N UNIT in S s: R UNIT/s (thread CPU C s: RC UNIT/s)".
void timed(const char* name, const char* unit, double seconds, std::size_t per_round,
           const std::function<void()>& round) {
    for (int i = 0; i < 3; ++i) round();
    std::size_t done = 0;
    const double cpu0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    double wall = 0.0;
    do {
        round();
        done += per_round;
        wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (wall < seconds);
    const double cpu = thread_cpu_s() - cpu0;
    const auto n = static_cast<double>(done);
    std::printf("%s: %zu %s in %.3f s: %.0f %s/s (thread CPU %.3f s: %.0f %s/s)\n", name, done,
                unit, wall, n / wall, unit, cpu, n / cpu, unit);
    std::fflush(stdout);
}

void bench_dis(const std::vector<std::vector<std::uint8_t>>& pdus,
               const std::vector<std::string>& parts, double seconds) {
    const auto wants = [&](std::string_view p) {
        return parts.empty() || std::find(parts.begin(), parts.end(), p) != parts.end();
    };
    std::vector<dis::EntityState> states;
    for (const auto& p : pdus) {
        auto r = dis::decode(p);
        if (!r || !std::holds_alternative<dis::EntityState>(*r)) {
            std::fprintf(stderr, "wake-bench-dis-signalk: a PDU of the set does not decode\n");
            std::exit(1);
        }
        states.push_back(std::get<dis::EntityState>(*r));
    }
    const std::size_t n = pdus.size();
    if (wants("dis-decode")) {
        timed("dis decode", "PDUs", seconds, n, [&] {
            double acc = 0.0;
            for (const auto& p : pdus) {
                auto r = dis::decode(p);
                if (r) acc += std::get<dis::EntityState>(*r).location_m.x;
            }
            sink_value = sink_value + acc;
        });
    }
    if (wants("dis-observe")) {
        timed("dis decode + observation_of", "PDUs", seconds, n, [&] {
            double acc = 0.0;
            for (const auto& p : pdus) {
                auto r = dis::decode(p);
                if (!r) continue;
                const wake::codec::Observation obs =
                    dis::observation_of(std::get<dis::EntityState>(*r));
                acc += obs.lat_deg.value_or(0.0) +
                       static_cast<double>(obs.vessel_key ? obs.vessel_key->size() : 0);
            }
            sink_value = sink_value + acc;
        });
    }
    if (wants("dis-extrapolate")) {
        double dt = 0.0;
        timed("dis extrapolate", "states", seconds, n, [&] {
            double acc = 0.0;
            dt = dt >= 2.0 ? 0.1 : dt + 0.1;
            for (const auto& s : states) acc += dis::extrapolate(s, dt).location_m.y;
            sink_value = sink_value + acc;
        });
        timed("dis extrapolate + observation_of", "states", seconds, n, [&] {
            double acc = 0.0;
            dt = dt >= 2.0 ? 0.1 : dt + 0.1;
            for (const auto& s : states) {
                acc += dis::observation_of(dis::extrapolate(s, dt)).lon_deg.value_or(0.0);
            }
            sink_value = sink_value + acc;
        });
    }
}

/// The 2-byte big-endian length and the PDU, for each: what open_dis_decode_bench.mjs reads.
bool write_pdus(const std::vector<std::vector<std::uint8_t>>& pdus, const std::string& file) {
    std::ofstream out{file, std::ios::binary};
    for (const auto& p : pdus) {
        const char length[2] = {static_cast<char>(p.size() >> 8), static_cast<char>(p.size())};
        out.write(length, 2);
        out.write(reinterpret_cast<const char*>(p.data()), static_cast<std::streamsize>(p.size()));
    }
    return static_cast<bool>(out);
}

/// One PDU a datagram, the set round after round, at `rate` PDUs/s for `seconds`, in bursts of
/// a millisecond's worth through sendmmsg(2) (so that the sender's own cost stays small beside
/// the receiver's). Prints "dis send: N PDUs in S s: R PDUs/s (E errors)".
int send_dis(const std::vector<std::vector<std::uint8_t>>& pdus, const std::string& to, double rate,
             double seconds) {
    const std::size_t colon = to.rfind(':');
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    unsigned port = 0;
    if (colon == std::string::npos ||
        std::from_chars(to.data() + colon + 1, to.data() + to.size(), port).ec != std::errc{} ||
        port == 0 || port > 65535 ||
        ::inet_pton(AF_INET, to.substr(0, colon).c_str(), &addr.sin_addr) != 1) {
        std::fprintf(stderr, "wake-bench-dis-signalk: --send-dis wants IPV4:PORT, not %s\n",
                     to.c_str());
        return 2;
    }
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
        std::perror("wake-bench-dis-signalk: socket");
        return 1;
    }
    constexpr std::size_t burst_max = 256;
    std::vector<iovec> iov(burst_max);
    std::vector<mmsghdr> msgs(burst_max);
    std::size_t sent = 0, errors = 0, next = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0.0;
    while (
        (elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) <
        seconds) {
        const double due = rate * elapsed;
        if (static_cast<double>(sent) >= due) {
            std::this_thread::sleep_for(std::chrono::microseconds(500));
            continue;
        }
        const auto want = static_cast<std::size_t>(due - static_cast<double>(sent)) + 1;
        const std::size_t burst = std::min(want, burst_max);
        for (std::size_t i = 0; i < burst; ++i) {
            const auto& p = pdus[(next + i) % pdus.size()];
            iov[i] = {const_cast<std::uint8_t*>(p.data()), p.size()};
            msgs[i] = {};
            msgs[i].msg_hdr.msg_iov = &iov[i];
            msgs[i].msg_hdr.msg_iovlen = 1;
        }
        const int k = ::sendmmsg(fd, msgs.data(), static_cast<unsigned>(burst), 0);
        if (k <= 0) {
            ++errors;  // ECONNREFUSED after an ICMP, or a full buffer: counted, not retried
            ++sent;
            ++next;
            continue;
        }
        sent += static_cast<std::size_t>(k);
        next += static_cast<std::size_t>(k);
    }
    ::close(fd);
    std::printf("dis send: %zu PDUs in %.3f s: %.0f PDUs/s (%zu errors)\n", sent - errors, elapsed,
                static_cast<double>(sent - errors) / elapsed, errors);
    return 0;
}

// --- Signal K -------------------------------------------------------------------------------

constexpr std::string_view self_context = "vessels.urn:mrn:imo:mmsi:230000001";

std::string number(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest, as JSON.stringify
    return {buf, r.ptr};
}

std::string timestamp(std::size_t i) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "2026-12-25T13:%02zu:%02zu.%03zuZ", (i / 60000) % 60,
                  (i / 1000) % 60, i % 1000);
    return buf;
}

/// One delta of one update, as signalk-server's JSON.stringify writes it.
std::string delta(std::string_view context, std::string_view sentence, std::string_view talker,
                  const std::string& time,
                  const std::vector<std::pair<std::string, std::string>>& values) {
    std::string out = R"({"context":")";
    out += context;
    out += R"(","updates":[{"source":{"sentence":")";
    out += sentence;
    out += R"(","talker":")";
    out += talker;
    out += R"(","type":"NMEA0183","label":"udp0183"},"$source":"udp0183.)";
    out += talker;
    out += R"(","timestamp":")";
    out += time;
    out += R"(","values":[)";
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (i > 0) out += ',';
        out += R"({"path":")";
        out += values[i].first;
        out += R"(","value":)";
        out += values[i].second;
        out += '}';
    }
    out += "]}]}";
    return out;
}

std::string position(double lat, double lon) {
    return R"({"longitude":)" + number(lon) + R"(,"latitude":)" + number(lat) + "}";
}

struct Deltas {
    std::vector<std::string> messages;
    std::size_t values = 0;
};

/// What one connection with waked's subscription gets, 20 rounds of own ship and 50 targets.
Deltas make_deltas() {
    constexpr std::size_t targets = 50, rounds = 20;
    std::mt19937 rng{7};
    std::uniform_real_distribution<double> u01{0.0, 1.0};
    Deltas d;
    const auto add = [&](std::string msg, std::size_t values) {
        d.messages.push_back(std::move(msg));
        d.values += values;
    };
    std::size_t clock_ms = 0;
    for (std::size_t t = 0; t < targets; ++t) {
        const std::string ctx = "vessels.urn:mrn:imo:mmsi:" + std::to_string(244000001 + t);
        const std::string time = timestamp(clock_ms += 3);
        add(delta(ctx, "VDM", "AI", time,
                  {{"", R"({"name":"TARGET )" + std::to_string(t) + "\"}"}}),
            1);
        add(delta(
                ctx, "VDM", "AI", time,
                {{"design.length", R"({"overall":)" + number(20.0 + 10.0 * double(t % 30)) + "}"}}),
            1);
        add(delta(ctx, "VDM", "AI", time, {{"design.beam", number(5.0 + double(t % 30))}}), 1);
        add(delta(ctx, "VDM", "AI", time,
                  {{"sensors.ais.fromBow", number(10.0 + 5.0 * double(t % 30))}}),
            1);
        add(delta(ctx, "VDM", "AI", time,
                  {{"sensors.ais.fromCenter", number(double(t % 7) - 3.0)}}),
            1);
    }
    for (std::size_t r = 0; r < rounds; ++r) {
        const std::string time = timestamp(clock_ms += 1000);
        const double lat = 54.3 + 1e-5 * double(r), lon = 10.1 + 1.3e-5 * double(r);
        const double cog = 2.0 * pi * u01(rng), sog = 6.0 * u01(rng);
        add(delta(self_context, "RMC", "GP", time, {{"navigation.position", position(lat, lon)}}),
            1);
        add(delta(self_context, "RMC", "GP", time,
                  {{"navigation.courseOverGroundTrue", number(cog)}}),
            1);
        add(delta(self_context, "RMC", "GP", time, {{"navigation.speedOverGround", number(sog)}}),
            1);
        add(delta(self_context, "HDT", "HE", time,
                  {{"navigation.headingTrue", number(cog + 0.01)}}),
            1);
        add(delta(self_context, "ROT", "TI", time,
                  {{"navigation.rateOfTurn", number(0.002 * u01(rng) - 0.001)}}),
            1);
        for (std::size_t t = 0; t < targets; ++t) {
            const std::string ctx = "vessels.urn:mrn:imo:mmsi:" + std::to_string(244000001 + t);
            const std::string tt = timestamp(clock_ms += 7);
            const double la = 54.2 + 1e-3 * double(t) + u01(rng) * 1e-4;
            const double lo = 10.0 + 1e-3 * double(t) + u01(rng) * 1e-4;
            const double c = 2.0 * pi * u01(rng), s = 8.0 * u01(rng);
            const double rot = 0.01 * u01(rng) - 0.005;
            add(delta(ctx, "VDM", "AI", tt, {{"navigation.position", position(la, lo)}}), 1);
            add(delta(ctx, "VDM", "AI", tt, {{"navigation.speedOverGround", number(s)}}), 1);
            add(delta(ctx, "VDM", "AI", tt, {{"navigation.courseOverGroundTrue", number(c)}}), 1);
            add(delta(ctx, "VDM", "AI", tt, {{"navigation.headingTrue", number(c)}}), 1);
            add(delta(ctx, "VDM", "AI", tt, {{"navigation.rateOfTurn", number(rot)}}), 1);
            if (r == t % rounds) {
                // A type 1 report whole, as a client without a subscription gets it.
                add(delta(ctx, "VDM", "AI", tt,
                          {{"navigation.position", position(la, lo)},
                           {"navigation.courseOverGroundTrue", number(c)},
                           {"navigation.speedOverGround", number(s)},
                           {"navigation.headingTrue", number(c)},
                           {"navigation.rateOfTurn", number(rot)},
                           {"navigation.state", R"("motoring")"},
                           {"navigation.specialManeuver", R"("not available")"},
                           {"sensors.ais.class", R"("A")"}}),
                    8);
            }
        }
    }
    return d;
}

/// One leaf of the full model as signalk-server 2.23 writes it.
std::string leaf(const std::string& value, std::string_view meta, const std::string& time) {
    return R"({"meta":)" + std::string{meta} + R"(,"value":)" + value +
           R"(,"$source":"udp0183.AI","timestamp":")" + time + R"(","sentence":"VDM"})";
}

/// GET /signalk/v1/api/ with `vessels` vessels: own ship and AIS targets with their static data.
std::string make_full_model(std::size_t vessels) {
    // The meta signalk-server 2.23 writes beside each leaf (from @signalk/signalk-schema).
    constexpr std::string_view m_sog =
        R"j({"units":"m/s","description":"Vessel speed over ground. If converting from AIS 'HIGH' value, set to 102.2 (Ais max value) and add warning in notifications"})j";
    constexpr std::string_view m_cog =
        R"j({"units":"rad","description":"Course over ground (true)"})j";
    constexpr std::string_view m_hdg =
        R"j({"units":"rad","description":"The current true north heading of the vessel, equals 'headingMagnetic adjusted for magneticVariation'"})j";
    constexpr std::string_view m_rot =
        R"j({"units":"rad/s","description":"Rate of turn (+ve is change to starboard). If the value is AIS RIGHT or LEFT, set to +-0.0206 rads and add warning in notifications"})j";
    constexpr std::string_view m_state =
        R"j({"description":"Current navigational state of the vessel"})j";
    constexpr std::string_view m_pos =
        R"j({"description":"The position of the vessel in 2 or 3 dimensions (WGS84 datum)","properties":{"longitude":{"type":"number","description":"Longitude","units":"deg","example":4.98765245},"latitude":{"type":"number","description":"Latitude","units":"deg","example":52.0987654},"altitude":{"type":"number","description":"Altitude","units":"m"}}})j";
    constexpr std::string_view m_len =
        R"j({"description":"The various lengths of the vessel","properties":{"overall":{"type":"number","description":"Length overall","units":"m"}}})j";
    constexpr std::string_view m_beam = R"j({"units":"m","description":"Beam length"})j";
    constexpr std::string_view m_type =
        R"j({"description":"The aisShipType of the vessel","properties":{"id":{"type":"number","description":"The ship type number"},"name":{"type":"string","description":"The ship type name"}}})j";
    constexpr std::string_view m_bow =
        R"j({"units":"m","description":"The distance from the bow to the sensor location"})j";
    constexpr std::string_view m_center =
        R"j({"units":"m","description":"The distance from the centerline to the sensor location, -ve to starboard, +ve to port"})j";
    std::mt19937 rng{11};
    std::uniform_real_distribution<double> u01{0.0, 1.0};
    std::string out = R"({"vessels":{)";
    for (std::size_t v = 0; v < vessels; ++v) {
        const std::string mmsi = std::to_string(v == 0 ? 230000001 : 244000000 + v);
        const std::string time = timestamp(1000 + 13 * v);
        const double c = 2.0 * pi * u01(rng);
        if (v > 0) out += ',';
        out += "\"urn:mrn:imo:mmsi:" + mmsi + R"(":{"mmsi":")" + mmsi + R"(","name":"VESSEL )" +
               std::to_string(v) + R"(","navigation":{)";
        out += R"("speedOverGround":)" + leaf(number(8.0 * u01(rng)), m_sog, time);
        out += R"(,"courseOverGroundTrue":)" + leaf(number(c), m_cog, time);
        out += R"(,"headingTrue":)" + leaf(number(c + 0.02), m_hdg, time);
        out += R"(,"rateOfTurn":)" + leaf(number(0.01 * u01(rng) - 0.005), m_rot, time);
        out += R"(,"state":)" + leaf(R"("motoring")", m_state, time);
        out += R"(,"specialManeuver":)" + leaf(R"("not available")", "{}", time);
        out +=
            R"(,"position":)" + leaf(position(54.2 + 0.5 * u01(rng), 10.0 + u01(rng)), m_pos, time);
        out += R"(},"design":{"length":)" +
               leaf(R"({"overall":)" + number(20.0 + double(v % 30) * 10.0) + "}", m_len, time);
        out += R"(,"beam":)" + leaf(number(5.0 + double(v % 30)), m_beam, time);
        out += R"(,"aisShipType":)" + leaf(R"({"id":70,"name":"Cargo ship"})", m_type, time);
        out += R"(},"sensors":{"ais":{"class":)" + leaf(R"("A")", "{}", time);
        out += R"(,"fromBow":)" + leaf(number(10.0 + 5.0 * double(v % 30)), m_bow, time);
        out += R"(,"fromCenter":)" + leaf(number(double(v % 7) - 3.0), m_center, time);
        out += "}}}";
    }
    out += R"(},"self":")";
    out += self_context;
    out +=
        R"(","version":"2.23.0","sources":{"udp0183":{"label":"udp0183","type":"NMEA0183","AI":{"talker":"AI","sentences":{"VDM":"2026-12-25T13:45:18.959Z"}}}}})";
    return out;
}

void bench_signalk(const std::vector<std::string>& parts, double seconds) {
    const auto wants = [&](std::string_view p) {
        return parts.empty() || std::find(parts.begin(), parts.end(), p) != parts.end();
    };
    if (wants("signalk-delta")) {
        const Deltas d = make_deltas();
        sk::Parser parser;
        // The hello first, as the server sends it: it sets the self.
        const sk::Outcome hello = parser.parse_message(
            R"({"name":"signalk-server","version":"2.23.0","self":"vessels.urn:mrn:imo:mmsi:230000001","roles":["master","main"],"timestamp":"2026-12-25T13:25:07.093Z"})");
        std::size_t observations = 0, rejects = hello.rejects.size(), bytes = 0;
        for (const std::string& m : d.messages) {
            const sk::Outcome o = parser.parse_message(m);
            observations += o.observations.size();
            rejects += o.rejects.size();
            bytes += m.size();
        }
        std::printf(
            "signalk deltas: %zu distinct (%zu values, %zu observations, %zu rejects, %.0f "
            "bytes each on average)\n",
            d.messages.size(), d.values, observations, rejects,
            static_cast<double>(bytes) / static_cast<double>(d.messages.size()));
        timed("signalk parse_message", "deltas", seconds, d.messages.size(), [&] {
            std::size_t acc = 0;
            for (const std::string& m : d.messages) {
                acc += parser.parse_message(m).observations.size();
            }
            sink_value = sink_value + static_cast<double>(acc);
        });
        std::printf("signalk values: %.3f values a delta (the rate above times it)\n",
                    static_cast<double>(d.values) / static_cast<double>(d.messages.size()));
    }
    if (wants("signalk-model")) {
        constexpr std::size_t vessels = 300;
        const std::string model = make_full_model(vessels);
        sk::Parser parser;
        const sk::Outcome first = parser.parse_full_model(model);
        std::printf(
            "signalk full model: %zu vessels, %zu bytes (%.0f a vessel), %zu observations, %zu "
            "rejects\n",
            vessels, model.size(), static_cast<double>(model.size()) / double(vessels),
            first.observations.size(), first.rejects.size());
        timed("signalk parse_full_model", "documents", seconds, 1, [&] {
            sink_value = sink_value +
                         static_cast<double>(parser.parse_full_model(model).observations.size());
        });
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"DIS and Signal K decode rates on one core"};
    double seconds = 1.0;
    int repetitions = 3;
    std::size_t entities = 400;
    std::vector<std::string> parts;
    std::string write_file, send_to;
    double rate = 20000.0;
    unsigned version = 0;
    app.add_option("--seconds", seconds, "each timed loop (or --send-dis's pour)")
        ->check(CLI::PositiveNumber);
    app.add_option("--repetitions", repetitions, "of each figure")->check(CLI::PositiveNumber);
    app.add_option("--entities", entities, "ESPDUs in the DIS set")->check(CLI::Range(1, 65534));
    app.add_option("--dis-version", version, "6 or 7: every PDU of the set that version (0: both)")
        ->check(CLI::IsMember({0U, 6U, 7U}));
    app.add_option("--part", parts, "only these (repeatable)")
        ->check(CLI::IsMember(
            {"dis-decode", "dis-observe", "dis-extrapolate", "signalk-delta", "signalk-model"}));
    app.add_option("--write-pdus", write_file,
                   "write the DIS set, length-prefixed, and exit unless --part is given");
    app.add_option("--send-dis", send_to, "IPV4:PORT: pour the DIS set there and exit");
    app.add_option("--rate", rate, "PDUs/s for --send-dis")->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    const std::vector<std::vector<std::uint8_t>> pdus = make_pdus(entities, version);
    if (!send_to.empty()) return send_dis(pdus, send_to, rate, seconds);
    if (!write_file.empty()) {
        if (!write_pdus(pdus, write_file)) {
            std::fprintf(stderr, "wake-bench-dis-signalk: cannot write %s\n", write_file.c_str());
            return 1;
        }
        std::size_t bytes = 0;
        for (const auto& p : pdus) bytes += p.size();
        std::printf("dis pdus: %zu ESPDUs (%zu bytes) written to %s\n", pdus.size(), bytes,
                    write_file.c_str());
        if (parts.empty()) return 0;
    }
    const auto wants_prefix = [&](std::string_view prefix) {
        if (parts.empty()) return true;
        return std::any_of(parts.begin(), parts.end(),
                           [&](const std::string& p) { return p.starts_with(prefix); });
    };
    for (int r = 0; r < repetitions; ++r) {
        if (wants_prefix("dis")) bench_dis(pdus, parts, seconds);
        if (wants_prefix("signalk")) bench_signalk(parts, seconds);
    }
    return 0;
}
