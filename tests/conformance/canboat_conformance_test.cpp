// Conformance (label `conformance`): the NMEA 2000 decoding of wake::codec against canboat's
// own decoder, @canboat/canboatjs's analyzerjs (installed from the npm registry by
// tools/wake.sh), over canboat's candump captures in ../shared/corpora/canboat. Both read the
// same file; for every PGN the codec decodes, each message canboat prints is paired, in order,
// with the codec's and every field the codec keeps is compared with canboat's: equal within
// the field's resolution, absent where canboat omits it (not available). A message the codec
// refuses must be one canboat shows no state for, or a GNSS fix canboat marks "no GNSS".
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "codec/candump.hpp"
#include "codec/n2k.hpp"

namespace {

namespace codec = wake::codec;
namespace n2k = wake::codec::n2k;
using Json = nlohmann::json;

constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr double kn_per_mps = 3600.0 / 1852.0;

/// What the codec made of one message: the observation or the reason, and the line (as in the
/// file) of the frame that completed it.
struct Ours {
    std::uint32_t pgn = 0;
    std::string line;
    std::optional<codec::Observation> observation;
    codec::Error error{};
};

/// A line without the blanks around it (canboat's "input" drops them).
std::string trimmed(std::string s) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!s.empty() && blank(s.back())) s.pop_back();
    std::size_t i = 0;
    while (i < s.size() && blank(s[i])) ++i;
    return s.substr(i);
}

std::vector<Ours> decode_ours(const std::string& path) {
    std::vector<Ours> out;
    std::ifstream in{path};
    std::string text;
    n2k::Decoder decoder;
    double last_s = 0.0;
    while (std::getline(in, text)) {
        const auto line = codec::candump::parse_line(text);
        if (!line || !*line) continue;
        const n2k::CanFrame& f = (*line)->frame;
        if (!f.extended || f.rtr || f.error || f.fd) continue;
        const std::uint32_t pgn = n2k::parse_can_id(f.id).pgn;
        if (!n2k::is_decoded(pgn)) continue;
        // A log without times (the screen form, the old one) never times a packet out.
        last_s = (*line)->time_s.value_or(last_s);
        auto r = decoder.decode_frame(f, last_s);
        if (r && !*r) continue;  // a fast packet waiting for more
        Ours o;
        o.pgn = pgn;
        o.line = trimmed(text);
        if (r) {
            o.observation = std::move(**r);
        } else {
            o.error = r.error();
        }
        out.push_back(std::move(o));
    }
    return out;
}

/// What `command` prints on stdout, and its exit status (-1 if it could not run).
std::pair<std::string, int> run(const std::string& command) {
    FILE* p = ::popen(command.c_str(), "r");
    if (p == nullptr) return {{}, -1};
    std::string text;
    std::array<char, 65536> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) text.append(buf.data(), n);
    return {std::move(text), ::pclose(p)};
}

std::vector<Json> decode_canboat(const std::string& path) {
    std::vector<Json> out;
    const std::string text =
        run(std::string{"'"} + WAKE_CANBOATJS_ANALYZER + "' < '" + path + "' 2>/dev/null").first;
    std::istringstream lines{text};
    std::string line;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] != '{') continue;
        Json j = Json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.contains("pgn")) continue;
        if (!n2k::is_decoded(j["pgn"].get<std::uint32_t>())) continue;
        out.push_back(std::move(j));
    }
    return out;
}

/// Compares one message; the disagreements, each as "field: ours vs canboat's".
class Comparison {
public:
    Comparison(const Json& fields, const codec::Observation& o) : f_(fields), o_(o) {}

    /// A number canboat prints in `unit_scale` × ours (ours is in degrees, canboat's in
    /// radians: 1 / deg_per_rad), within `tolerance` in canboat's units.
    void number(const char* name, const std::optional<double>& ours, double scale,
                double tolerance) {
        const bool theirs = f_.contains(name) && f_[name].is_number();
        if (!theirs && !ours) return;
        if (theirs != ours.has_value()) {
            problems_.push_back(std::string{name} +
                                (ours ? ": ours, canboat's none" : ": canboat's, ours none"));
            return;
        }
        const double a = *ours * scale;
        const double b = f_[name].get<double>();
        if (std::abs(a - b) > tolerance) {
            problems_.push_back(std::string{name} + ": " + std::to_string(a) + " vs " +
                                std::to_string(b));
        }
    }
    void text(const char* name, const std::optional<std::string>& ours) {
        const bool theirs =
            f_.contains(name) && f_[name].is_string() && !f_[name].get<std::string>().empty();
        if (!theirs && !ours) return;
        if (!theirs || !ours || *ours != f_[name].get<std::string>()) {
            problems_.push_back(std::string{name} + ": '" + ours.value_or("") + "' vs " +
                                (f_.contains(name) ? f_[name].dump() : "none"));
        }
    }
    void integer(const char* name, std::optional<std::uint64_t> ours) {
        const bool theirs = f_.contains(name) && f_[name].is_number();
        if (!theirs && !ours) return;
        if (!theirs || !ours || *ours != f_[name].get<std::uint64_t>()) {
            problems_.push_back(std::string{name} + ": " +
                                (ours ? std::to_string(*ours) : std::string{"none"}) + " vs " +
                                (f_.contains(name) ? f_[name].dump() : "none"));
        }
    }
    [[nodiscard]] const Json& fields() const { return f_; }
    [[nodiscard]] std::vector<std::string> problems() const { return problems_; }
    void problem(std::string p) { problems_.push_back(std::move(p)); }

private:
    const Json& f_;
    const codec::Observation& o_;
    std::vector<std::string> problems_;
};

std::optional<double> sum(const std::optional<double>& a, const std::optional<double>& b) {
    if (!a || !b) return std::nullopt;
    return *a + *b;
}

double wrap_rad(double r) {
    r = std::fmod(r, 2.0 * std::numbers::pi);
    return r < 0 ? r + 2.0 * std::numbers::pi : r;
}

void compare_fields(std::uint32_t pgn, Comparison& c, const codec::Observation& o) {
    const Json& f = c.fields();
    const double rad = 1.0 / deg_per_rad;
    const double mps = 1.0 / kn_per_mps;
    const auto hull = [&] {
        // Length and beam, the reference point from starboard and bow: ours as the distances
        // to the four extremes.
        c.number("Position reference from Bow", o.to_bow_m, 1.0, 0.051);
        c.number("Position reference from Starboard", o.to_starboard_m, 1.0, 0.051);
        c.number("Length", sum(o.to_bow_m, o.to_stern_m), 1.0, 0.051);
        c.number("Beam", sum(o.to_port_m, o.to_starboard_m), 1.0, 0.051);
    };
    switch (pgn) {
        case 127250: {
            const std::string reference = f.value("Reference", "");
            c.number("Variation", o.magnetic_variation_deg, rad, 0.5e-4);
            if (reference == "True") {
                c.number("Heading", o.heading_true_deg, rad, 0.5e-4);
            } else if (reference == "Magnetic" && f.contains("Heading")) {
                // Ours: sensor + deviation.
                const double deviation = f.value("Deviation", 0.0);
                if (!o.heading_magnetic_deg) {
                    c.problem("Heading: magnetic, ours none");
                } else if (std::abs(wrap_rad(*o.heading_magnetic_deg * rad - deviation) -
                                    f["Heading"].get<double>()) > 0.5e-4) {
                    c.problem("Heading (magnetic): differs");
                }
            }
            break;
        }
        case 127251:
            c.number("Rate", o.rot_deg_per_min, rad / 60.0, 1e-8);
            break;
        case 127258:
            c.number("Variation", o.magnetic_variation_deg, rad, 0.5e-4);
            break;
        case 128259:
            c.number("Speed Water Referenced", o.stw_kn, mps, 0.0051);
            c.number("Speed Ground Referenced", o.sog_kn, mps, 0.0051);
            break;
        case 129025:
            c.number("Latitude", o.lat_deg, 1.0, 0.6e-7);
            c.number("Longitude", o.lon_deg, 1.0, 0.6e-7);
            break;
        case 129026:
            if (f.value("COG Reference", "") == "True")
                c.number("COG", o.cog_true_deg, rad, 0.5e-4);
            c.number("SOG", o.sog_kn, mps, 0.0051);
            break;
        case 129029:
            c.number("Latitude", o.lat_deg, 1.0, 1e-9);
            c.number("Longitude", o.lon_deg, 1.0, 1e-9);
            if (f.contains("Date")) {
                const std::string d = f["Date"].get<std::string>();  // 2013.03.01
                const int want = std::stoi(d.substr(0, 4)) * 10000 +
                                 std::stoi(d.substr(5, 2)) * 100 + std::stoi(d.substr(8, 2));
                if (o.utc_date_yyyymmdd != std::optional<std::int32_t>{want}) c.problem("Date");
            }
            if (f.contains("Time")) {
                const std::string t = f["Time"].get<std::string>();  // 19:28:16[.xxx]
                const double want = std::stoi(t.substr(0, 2)) * 3600.0 +
                                    std::stoi(t.substr(3, 2)) * 60.0 + std::stod(t.substr(6));
                if (!o.utc_time_s_of_day || std::abs(*o.utc_time_s_of_day - want) > 0.001) {
                    c.problem("Time");
                }
            }
            break;
        case 129038:
        case 129039:
            c.integer("User ID", o.mmsi);
            c.number("Latitude", o.lat_deg, 1.0, 0.6e-7);
            c.number("Longitude", o.lon_deg, 1.0, 0.6e-7);
            c.number("COG", o.cog_true_deg, rad, 0.5e-4);
            c.number("SOG", o.sog_kn, mps, 0.0051);
            c.number("Heading", o.heading_true_deg, rad, 0.5e-4);
            if (pgn == 129038) c.number("Rate of Turn", o.rot_deg_per_min, rad / 60.0, 2e-5);
            break;
        case 129794:
            c.integer("User ID", o.mmsi);
            c.text("Callsign", o.callsign);
            c.text("Name", o.name);
            hull();
            c.number("Draft", o.draught_m, 1.0, 0.0051);
            break;
        case 129809:
            c.integer("User ID", o.mmsi);
            c.text("Name", o.name);
            break;
        case 129810:
            c.integer("User ID", o.mmsi);
            c.text("Callsign", o.callsign);
            hull();
            c.integer("Mothership User ID", o.mothership_mmsi
                                                ? std::optional<std::uint64_t>{*o.mothership_mmsi}
                                                : std::nullopt);
            break;
        default:
            break;
    }
}

class CanboatConformance : public ::testing::TestWithParam<const char*> {};

TEST_P(CanboatConformance, EveryDecodedFieldAgreesWithCanboatjs) {
    ASSERT_TRUE(std::filesystem::exists(WAKE_CANBOATJS_ANALYZER))
        << WAKE_CANBOATJS_ANALYZER
        << " is missing: tools/wake.sh installs @canboat/canboatjs from the npm registry";
    const std::string path = std::string{WAKE_CANBOAT_CORPUS_DIR} + "/" + GetParam();
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const std::vector<Ours> ours = decode_ours(path);
    const std::vector<Json> theirs = decode_canboat(path);
    ASSERT_GT(theirs.size(), 100U) << "analyzerjs printed too little";

    // Pair per PGN, in order.
    std::map<std::uint32_t, std::vector<const Ours*>> by_pgn;
    for (const Ours& o : ours) by_pgn[o.pgn].push_back(&o);
    std::map<std::uint32_t, std::size_t> next;
    std::map<std::uint32_t, std::size_t> compared;
    std::vector<std::string> problems;
    for (const Json& j : theirs) {
        const auto pgn = j["pgn"].get<std::uint32_t>();
        std::size_t& k = next[pgn];
        const std::string last = trimmed(j["input"].back().get<std::string>());
        // canboat prints a message at its last frame: pair with ours of the same frame.
        while (k < by_pgn[pgn].size() && by_pgn[pgn][k]->line != last) {
            problems.push_back("PGN " + std::to_string(pgn) + " at '" + by_pgn[pgn][k]->line +
                               "': ours only");
            ++k;
        }
        if (k == by_pgn[pgn].size()) {
            problems.push_back("PGN " + std::to_string(pgn) + " at '" + last + "': canboat's only");
            continue;
        }
        const Ours& o = *by_pgn[pgn][k++];
        ++compared[pgn];
        const Json fields = j.value("fields", Json::object());
        if (!o.observation) {
            // Refused: only where canboat shows nothing to keep either.
            const bool no_fix =
                o.error == codec::Error::invalid_status && fields.value("Method", "") == "no GNSS";
            const bool nothing = o.error == codec::Error::empty_field;
            if (!no_fix && !nothing) {
                problems.push_back("PGN " + std::to_string(pgn) + " at '" + o.line + "': ours " +
                                   std::string{codec::error_name(o.error)} + ", canboat " +
                                   fields.dump());
            }
            continue;
        }
        Comparison c{fields, *o.observation};
        compare_fields(pgn, c, *o.observation);
        for (const std::string& p : c.problems()) {
            problems.push_back("PGN " + std::to_string(pgn) + " at '" + o.line + "': " + p);
        }
    }
    std::size_t total = 0;
    std::string summary;
    for (const auto& [pgn, n] : compared) {
        total += n;
        summary += " " + std::to_string(pgn) + ":" + std::to_string(n);
    }
    std::printf("%s: %zu messages compared (%s)\n", GetParam(), total, summary.c_str());
    EXPECT_GT(total, 100U);
    for (std::size_t i = 0; i < problems.size() && i < 20; ++i) ADD_FAILURE() << problems[i];
    EXPECT_EQ(problems.size(), 0U);
}

// wake-decode prints a candump log as analyzerjs does: the same objects in the same order for
// the PGNs decoded here, one per message (those waked ignores, with nothing available or a
// GNSS fix of "no GNSS", included), each field it prints named as canboat names it and equal
// within the field's resolution (canboat prints lookups as texts where wake-decode prints
// numbers, and fields wake-decode does not read it does not print).
TEST_P(CanboatConformance, WakeDecodePrintsCanboatsFieldsForTheDecodedPgns) {
    ASSERT_TRUE(std::filesystem::exists(WAKE_CANBOATJS_ANALYZER)) << WAKE_CANBOATJS_ANALYZER;
    const std::string path = std::string{WAKE_CANBOAT_CORPUS_DIR} + "/" + GetParam();
    const std::vector<Json> theirs = decode_canboat(path);
    std::vector<Json> ours;
    {
        const auto [text, status] = run(std::string{"'"} + WAKE_DECODE_BIN + "' '" + path + "'");
        ASSERT_EQ(status, 0);
        std::istringstream lines{text};
        for (std::string line; std::getline(lines, line);) {
            Json j = Json::parse(line, nullptr, false);
            ASSERT_FALSE(j.is_discarded()) << line;
            if (j.contains("pgn")) ours.push_back(std::move(j));
        }
    }
    EXPECT_EQ(ours.size(), theirs.size()) << "not one object per message";
    // Pair per PGN in order.
    std::map<std::uint32_t, std::vector<const Json*>> by_pgn;
    for (const Json& j : ours) by_pgn[j["pgn"].get<std::uint32_t>()].push_back(&j);
    std::map<std::uint32_t, std::size_t> next;
    std::size_t compared = 0;
    std::size_t fields = 0;
    std::vector<std::string> problems;
    for (const Json& t : theirs) {
        const auto pgn = t["pgn"].get<std::uint32_t>();
        const Json& tf = t["fields"];
        std::size_t& k = next[pgn];
        if (k == by_pgn[pgn].size()) {
            problems.push_back("PGN " + std::to_string(pgn) + ": canboat's only");
            continue;
        }
        const Json& o = *by_pgn[pgn][k++];
        ++compared;
        if (o["src"] != t["src"] || o["prio"] != t["prio"] || o["dst"] != t["dst"] ||
            o["description"] != t["description"]) {
            problems.push_back("PGN " + std::to_string(pgn) + ": header " + o.dump());
        }
        for (const auto& [name, value] : o["fields"].items()) {
            ++fields;
            if (!tf.contains(name)) {
                problems.push_back("PGN " + std::to_string(pgn) + ": " + name + " not canboat's");
                continue;
            }
            const Json& c = tf[name];
            if (value.is_number() && c.is_number()) {
                const double a = value.get<double>();
                const double b = c.get<double>();
                if (std::abs(a - b) > 1e-6 * std::max(1.0, std::abs(b))) {
                    problems.push_back("PGN " + std::to_string(pgn) + ": " + name + " " +
                                       value.dump() + " vs " + c.dump());
                }
            } else if (value.is_string() && c.is_string() && value != c) {
                problems.push_back("PGN " + std::to_string(pgn) + ": " + name + " " + value.dump() +
                                   " vs " + c.dump());
            }
        }
    }
    std::printf("%s: %zu objects, %zu fields compared\n", GetParam(), compared, fields);
    EXPECT_GT(compared, 100U);
    for (std::size_t i = 0; i < problems.size() && i < 20; ++i) ADD_FAILURE() << problems[i];
    EXPECT_EQ(problems.size(), 0U);
}

// A device without a fix sends PGN 129025 and 129026 with every value "not available"
// (0x7FFFFFFF, 0xFFFF): analyzerjs prints each message with those fields left out, and so
// must wake-decode, object for object, though waked itself keeps nothing of them.
TEST(CanboatConformanceNotAvailable, WakeDecodePrintsAMessageOfNothingAsAnalyzerjsDoes) {
    ASSERT_TRUE(std::filesystem::exists(WAKE_CANBOATJS_ANALYZER)) << WAKE_CANBOATJS_ANALYZER;
    const std::string path = ::testing::TempDir() + "/not_available.candump";
    {
        std::ofstream log{path};
        for (int i = 0; i < 10; ++i) {
            log << "(17000000" << 10 + i << ".000000) can0 09F80101#FFFFFF7FFFFFFF7F\n"
                << "(17000000" << 10 + i << ".100000) can0 09F80201#FFFCFFFFFFFFFFFF\n";
        }
    }
    const std::vector<Json> theirs = decode_canboat(path);
    ASSERT_EQ(theirs.size(), 20U) << "analyzerjs no longer prints such messages";
    const auto [text, status] = run(std::string{"'"} + WAKE_DECODE_BIN + "' '" + path + "'");
    ASSERT_EQ(status, 0);
    std::vector<Json> ours;
    std::istringstream lines{text};
    for (std::string line; std::getline(lines, line);) ours.push_back(Json::parse(line));
    ASSERT_EQ(ours.size(), theirs.size()) << text;
    for (std::size_t i = 0; i < ours.size(); ++i) {
        SCOPED_TRACE(ours[i].dump());
        EXPECT_EQ(ours[i]["pgn"], theirs[i]["pgn"]);
        EXPECT_EQ(ours[i]["src"], theirs[i]["src"]);
        EXPECT_EQ(ours[i]["fields"], theirs[i]["fields"]);
    }
    // waked keeps nothing of them: the codec refuses each as empty_field.
    for (const auto& [line, pgn] : {std::pair{"(1) can0 09F80101#FFFFFF7FFFFFFF7F", 129025},
                                    std::pair{"(1) can0 09F80201#FFFCFFFFFFFFFFFF", 129026}}) {
        SCOPED_TRACE(pgn);
        n2k::Decoder d;
        const auto r = d.decode_frame((*codec::candump::parse_line(line))->frame, 1.0);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error(), codec::Error::empty_field);
    }
}

// A class A position report whose first two frames came 1.2 s before the other three (seen on
// a real bus): analyzerjs puts it together, and so does wake-decode.
TEST(CanboatConformanceSlowFastPacket, WakeDecodePutsItTogetherAsAnalyzerjsDoes) {
    ASSERT_TRUE(std::filesystem::exists(WAKE_CANBOATJS_ANALYZER)) << WAKE_CANBOATJS_ANALYZER;
    const std::string path = ::testing::TempDir() + "/slow_fast_packet.candump";
    {
        std::ofstream log{path};
        log << "(1502984871.313729) slcan0 11F80E2B#401C01603AED0E8A\n"
               "(1502984871.323919) slcan0 11F80E2B#413445FF10DA811B\n"
               "(1502984872.533430) slcan0 11F80E2B#4290CDEA0000C05E\n"
               "(1502984872.544306) slcan0 11F80E2B#430065A800000000\n"
               "(1502984872.553569) slcan0 11F80E2B#44FFFFFFFFFFFFFF\n";
    }
    const std::vector<Json> theirs = decode_canboat(path);
    ASSERT_EQ(theirs.size(), 1U);
    const auto [text, status] = run(std::string{"'"} + WAKE_DECODE_BIN + "' '" + path + "'");
    ASSERT_EQ(status, 0);
    const Json ours = Json::parse(text, nullptr, false);
    ASSERT_FALSE(ours.is_discarded()) << text;
    EXPECT_EQ(ours["pgn"], 129038);
    EXPECT_EQ(ours["fields"]["User ID"], theirs[0]["fields"]["User ID"]);
    EXPECT_EQ(ours["fields"]["Latitude"], theirs[0]["fields"]["Latitude"]);
}

INSTANTIATE_TEST_SUITE_P(Samples, CanboatConformance,
                         ::testing::Values("candumpSample1.txt", "candumpSample2.txt",
                                           "candumpSample3.txt"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                             std::string n = i.param;
                             return n.substr(0, n.find('.'));
                         });

}  // namespace
