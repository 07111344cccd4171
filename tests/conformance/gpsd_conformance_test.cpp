// Conformance with gpsd: wake-decode and Debian's `gpsdecode -j` (gpsd-clients) decode gpsd's
// own AIS corpus, sample.aivdm, and must agree on every field of every message of the types the
// codec decodes (1, 2, 3, 5, 18, 19, 24); floats are compared as gpsd prints them, to the
// decimals it prints. wake-decode must also agree with gpsd's committed golden output,
// sample.aivdm.js.chk, and both must see the same messages (type, repeat, MMSI) in the same
// order, whatever their type.
//
// A last test builds messages with every code value the decoded types have (navigational
// status, ship type, EPFD, the special rate-of-turn, speed, course and position codes, text
// padding, type 24 pairing) and holds wake-decode to gpsdecode over those too.
//
// The corpus lives outside the project (../shared/corpora/gpsd); without it those tests skip.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "test_sentences.hpp"

namespace {

using Json = nlohmann::json;

const std::filesystem::path corpus_dir{WAKE_GPSD_CORPUS_DIR};
const std::filesystem::path corpus = corpus_dir / "sample.aivdm";
const std::filesystem::path golden = corpus_dir / "sample.aivdm.js.chk";
const std::set<int> decoded_types{1, 2, 3, 5, 18, 19, 24};

// gpsd's sample has a fragment of 88 characters (its channel-multiplexing test), beyond the
// 82 of NMEA 0183; gpsd accepts it, and so does wake-decode with its default limit.
const std::string wake_decode = std::string{"'"} + WAKE_DECODE_BIN + "'";

/// Lines a shell command prints on stdout (stderr discarded: gpsdecode reports corpus errors).
std::vector<std::string> run(const std::string& command) {
    std::vector<std::string> lines;
    FILE* pipe = ::popen((command + " 2>/dev/null").c_str(), "r");
    if (pipe == nullptr) return lines;
    std::string line;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
        line += buffer.data();
        if (!line.empty() && line.back() == '\n') {
            line.pop_back();
            lines.push_back(line);
            line.clear();
        }
    }
    if (!line.empty()) lines.push_back(line);
    ::pclose(pipe);
    return lines;
}

std::vector<std::string> read_lines(const std::filesystem::path& file) {
    std::vector<std::string> lines;
    std::ifstream in{file};
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::string corpus_on_stdin(const std::string& program) {
    return program + " < '" + corpus.string() + "'";
}

struct Message {
    std::string text;
    Json json;
};

/// The AIS objects of an output, optionally only those of the decoded types.
std::vector<Message> ais_messages(const std::vector<std::string>& lines, bool decoded_only) {
    std::vector<Message> out;
    for (const std::string& line : lines) {
        Json j = Json::parse(line, nullptr, false);
        if (j.is_discarded() || j.value("class", "") != "AIS") continue;
        if (decoded_only && decoded_types.count(j.value("type", -1)) == 0) continue;
        out.push_back({line, std::move(j)});
    }
    return out;
}

/// The decimals gpsd printed for `key` in its line ("lon":-123.395383 → 6).
std::optional<int> printed_decimals(const std::string& line, const std::string& key) {
    const std::string needle = "\"" + key + "\":";
    const std::size_t at = line.find(needle);
    if (at == std::string::npos) return std::nullopt;
    std::size_t i = at + needle.size();
    while (i < line.size() && (line[i] == '-' || (line[i] >= '0' && line[i] <= '9'))) ++i;
    if (i >= line.size() || line[i] != '.') return 0;
    int decimals = 0;
    for (++i; i < line.size() && line[i] >= '0' && line[i] <= '9'; ++i) ++decimals;
    return decimals;
}

std::string fixed(double v, int decimals) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, v);
    return text;
}

/// Every field of gpsd's object, and no other, with the same value.
void expect_same_fields(const Message& gpsd, const Message& wake) {
    SCOPED_TRACE("gpsd: " + gpsd.text);
    SCOPED_TRACE("wake: " + wake.text);
    for (const auto& [key, expected] : gpsd.json.items()) {
        SCOPED_TRACE(key);
        ASSERT_TRUE(wake.json.contains(key)) << "field missing";
        const Json& actual = wake.json.at(key);
        if (expected.is_number_float()) {
            ASSERT_TRUE(actual.is_number());
            const int decimals = printed_decimals(gpsd.text, key).value_or(6);
            EXPECT_EQ(fixed(actual.get<double>(), decimals),
                      fixed(expected.get<double>(), decimals));
        } else if (key == "turn" && expected.is_number() && actual.is_number()) {
            // wake-decode keeps the sign of the rate of turn, gpsd 3.22 drops it
            // (tools/wake-decode/json_output.hpp).
            EXPECT_EQ(std::abs(actual.get<int>()), expected.get<int>());
        } else {
            EXPECT_EQ(actual, expected);
        }
    }
    for (const auto& [key, value] : wake.json.items()) {
        // "dropped" is wake-decode's own: the fields waked would not believe (json_output.hpp).
        if (key == "dropped") continue;
        EXPECT_TRUE(gpsd.json.contains(key)) << "field gpsd does not print: " << key;
    }
}

void expect_agreement(const std::vector<std::string>& gpsd_lines,
                      const std::vector<std::string>& wake_lines) {
    const std::vector<Message> gpsd = ais_messages(gpsd_lines, true);
    const std::vector<Message> wake = ais_messages(wake_lines, true);
    std::set<int> types_seen;
    for (const Message& m : gpsd) types_seen.insert(m.json.at("type").get<int>());
    EXPECT_EQ(types_seen, decoded_types) << "the input no longer covers every decoded type";
    ASSERT_EQ(wake.size(), gpsd.size()) << "not the same messages of the decoded types";
    for (std::size_t i = 0; i < gpsd.size(); ++i) expect_same_fields(gpsd[i], wake[i]);
}

void expect_same_headers(const std::vector<std::string>& gpsd_lines,
                         const std::vector<std::string>& wake_lines) {
    const std::vector<Message> gpsd = ais_messages(gpsd_lines, false);
    const std::vector<Message> wake = ais_messages(wake_lines, false);
    ASSERT_EQ(wake.size(), gpsd.size());
    for (std::size_t i = 0; i < gpsd.size(); ++i) {
        SCOPED_TRACE("gpsd: " + gpsd[i].text);
        SCOPED_TRACE("wake: " + wake[i].text);
        for (const char* key : {"class", "type", "repeat", "mmsi"}) {
            EXPECT_EQ(wake[i].json.at(key), gpsd[i].json.at(key)) << key;
        }
    }
}

bool have_gpsdecode() {
    return std::system("command -v gpsdecode >/dev/null 2>&1") == 0;
}

constexpr const char* install_hint =
    "gpsdecode not found: install gpsd-clients (apt-get install gpsd-clients); the suite's "
    "install step (tools/wake.sh) provides it";

/// One sentence per message, each code value of each field once.
std::vector<std::string> every_code() {
    namespace t = wake::codec::testing;
    std::vector<std::string> lines;
    for (int status = 0; status < 16; ++status) {
        lines.push_back(t::vdm(t::build(t::ClassA{.status = status})));
    }
    for (const int rot : {-128, -127, -126, -50, -5, -1, 0, 1, 2, 5, 50, 126, 127}) {
        lines.push_back(t::vdm(t::build(t::ClassA{.type = 2, .rot = rot})));
    }
    for (const int sog : {0, 1, 1021, 1022, 1023}) {
        lines.push_back(t::vdm(t::build(t::ClassA{.type = 3, .sog = sog})));
    }
    for (const int cog : {0, 3599, 3600, 4095}) {
        lines.push_back(t::vdm(t::build(t::ClassA{.cog = cog, .heading = 511})));
    }
    lines.push_back(t::vdm(t::build(t::ClassA{.lon = 181 * 600000, .lat = 91 * 600000})));
    lines.push_back(t::vdm(t::build(t::ClassA{.lon = -180 * 600000, .lat = -90 * 600000})));
    lines.push_back(t::vdm(t::build(t::ClassA{.second = 63, .maneuver = 2, .raim = 1})));
    for (int ship_type = 0; ship_type < 256; ship_type += ship_type < 100 ? 1 : 31) {
        lines.push_back(t::vdm(t::build(t::StaticVoyage{.ship_type = ship_type})));
    }
    for (int epfd = 0; epfd < 16; ++epfd) {
        lines.push_back(t::vdm(t::build(t::StaticVoyage{.epfd = epfd})));
    }
    lines.push_back(t::vdm(t::build(t::StaticVoyage{.callsign = "",
                                                    .name = "  LEAD  TRAIL   ",
                                                    .month = 0,
                                                    .day = 0,
                                                    .hour = 24,
                                                    .minute = 60,
                                                    .draught = 255,
                                                    .destination = "AB@CD"})));
    lines.push_back(t::vdm(t::build(t::ClassB{.sog = 1023, .cog = 3600, .heading = 359})));
    lines.push_back(t::vdm(t::build(t::ClassB{.lon = 181 * 600000, .lat = 91 * 600000})));
    lines.push_back(t::vdm(t::build(t::ClassBExtended{.sog = 1022, .name = "", .ship_type = 37})));
    // Type 24: A then B pairs, a B without its A, and an auxiliary craft with its mothership.
    lines.push_back(t::vdm(t::build_24a(271000001, "ALPHA")));
    lines.push_back(t::vdm(t::build_24b(271000001, 37, "TC0001", 1, 9, 2, 2)));
    lines.push_back(t::vdm(t::build_24b(271000002, 52, "TC0002", 3, 20, 4, 4)));
    lines.push_back(t::vdm(t::build_24a(981234567, "TENDER")));
    lines.push_back(t::vdm(t::build_24b(981234567, 0, "", 0, 0, 0, 0, 271000001)));
    return lines;
}

TEST(ConformanceCodes, WakeDecodeAgreesWithGpsdecodeOnEveryCode) {
    ASSERT_TRUE(have_gpsdecode()) << install_hint;
    const std::filesystem::path probe = std::filesystem::temp_directory_path() /
                                        ("wake-every-code-" + std::to_string(::getpid()) + ".txt");
    {
        std::ofstream out{probe};
        for (const std::string& line : every_code()) out << line;
    }
    // Single sentences for type 5 and 19 are longer than NMEA 0183's 82 characters; gpsd takes
    // them, and so does wake-decode by default.
    const std::string input = " < '" + probe.string() + "'";
    const std::vector<std::string> gpsd = run("gpsdecode -j" + input);
    const std::vector<std::string> wake = run(wake_decode + input);
    std::filesystem::remove(probe);
    expect_agreement(gpsd, wake);
}

class Conformance : public ::testing::Test {
protected:
    void SetUp() override {
        if (!std::filesystem::exists(corpus) || !std::filesystem::exists(golden)) {
            GTEST_SKIP() << "gpsd corpus not found at " << corpus_dir
                         << ": conformance needs ../shared/corpora/gpsd beside the project";
        }
    }
};

TEST_F(Conformance, WakeDecodeAgreesWithGpsdecode) {
    ASSERT_TRUE(have_gpsdecode()) << install_hint;
    const std::vector<std::string> gpsd = run(corpus_on_stdin("gpsdecode -j"));
    const std::vector<std::string> wake = run(corpus_on_stdin(wake_decode));
    ASSERT_FALSE(gpsd.empty()) << "gpsdecode printed nothing";
    expect_agreement(gpsd, wake);
}

TEST_F(Conformance, WakeDecodeAgreesWithTheGoldenOutput) {
    expect_agreement(read_lines(golden), run(corpus_on_stdin(wake_decode)));
}

TEST_F(Conformance, WakeDecodeSeesTheSameMessagesAsGpsd) {
    expect_same_headers(read_lines(golden), run(corpus_on_stdin(wake_decode)));
}

}  // namespace
