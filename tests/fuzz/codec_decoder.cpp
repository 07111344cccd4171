// Fuzz target: the codec's datagram decoder (wake::codec::Decoder::decode_datagram), what
// every UDP datagram of a sentence source goes through.
//
// Input: two option bytes, then the datagram. Byte 0, bit 0: require_checksum; bit 1: fix
// checksums before decoding. Byte 1: max_sentence_length (0: the default, else 2 × the
// value). With fixing on, every `*hh` of a sentence and of an IEC 61162-450 tag block
// (`\s:...,c:...*hh\`) is rewritten to the right checksum: a random mutation almost never
// gets one right, so without it the fuzzer stopped at bad_checksum and never reached the
// tag-block codes d/g/t or the sentence parsers behind them. The datagram is decoded twice,
// the second time 10 s later, so that AIS fragment timeouts and reassembly across datagrams
// are reached too.
#include <string>

#include "codec/decoder.hpp"
#include "codec/framing.hpp"
#include "fuzz_support.hpp"

namespace {

char hex_digit(unsigned v) {
    return "0123456789ABCDEF"[v & 0xFU];
}

// XOR of [from, to) written as two hex digits at `at`, `at + 1` if they are inside the line.
void put_checksum(std::string& s, std::size_t from, std::size_t to, std::size_t line_end) {
    const unsigned x = wake::codec::nmea::checksum(std::string_view{s}.substr(from, to - from));
    if (to + 2 < line_end + 1 && to + 2 <= s.size()) {
        s[to + 1] = hex_digit(x >> 4U);
        s[to + 2] = hex_digit(x);
    }
}

// Rewrites the checksums of every line in place.
void fix_checksums(std::string& s) {
    std::size_t begin = 0;
    while (begin < s.size()) {
        std::size_t end = s.find('\n', begin);
        if (end == std::string::npos) end = s.size();
        std::size_t at = begin;
        // A tag block: `\`, parameters, `*hh`, `\`; its checksum covers what lies between.
        if (at < end && s[at] == '\\') {
            const std::size_t close = s.find('\\', at + 1);
            if (close != std::string::npos && close < end) {
                const std::size_t star = s.rfind('*', close);
                if (star != std::string::npos && star > at) put_checksum(s, at + 1, star, close);
                at = close + 1;
            }
        }
        // The sentence: `$` or `!`, then everything up to `*`.
        const std::size_t start = s.find_first_of("$!", at);
        if (start != std::string::npos && start < end) {
            const std::size_t star = s.find('*', start);
            if (star != std::string::npos && star < end) put_checksum(s, start + 1, star, end);
        }
        begin = end + 1;
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    wake::codec::DecoderOptions options;
    options.sentence.require_checksum = (data[0] & 1U) != 0;
    if (data[1] != 0) options.sentence.max_sentence_length = 2U * data[1];
    std::string datagram{wake::fuzz::as_text(data + 2, size - 2)};
    if ((data[0] & 2U) != 0) fix_checksums(datagram);

    wake::codec::Decoder decoder{options};
    std::size_t decoded = 0;
    const auto sink = [&](auto&& result) {
        if (!result.has_value()) {
            wake::fuzz::consume(result.error());
            return;
        }
        if (!result.value()) return;  // an AIS fragment waiting for the rest
        const wake::codec::Observation& o = *result.value();
        wake::fuzz::consume(o);
        decoded += o.sentence.size() + o.talker.size();
        if (o.lat_deg) wake::fuzz::consume(*o.lat_deg);
        if (o.vessel_key) decoded += o.vessel_key->size();
    };
    decoder.decode_datagram(datagram, 0.0, sink);
    decoder.decode_datagram(datagram, 10.0, sink);
    wake::fuzz::consume(decoded);
    wake::fuzz::consume(decoder.ais_stats());
    return 0;
}
