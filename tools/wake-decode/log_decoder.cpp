// A log to JSON lines, one line at a time; see log_decoder.hpp.
#include "log_decoder.hpp"

#include "codec/candump.hpp"
#include "codec/iec61162_450.hpp"
#include "codec/nmea0183.hpp"

namespace wake::decode {

namespace {

namespace codec = wake::codec;

std::string_view trim_end(std::string_view s) noexcept {
    while (!s.empty() &&
           (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\t')) {
        s.remove_suffix(1);
    }
    return s;
}

/// The NMEA 0183 reading of a line: what follows a `UdPbC\0` header, without trailing blanks;
/// empty or a `#` comment for a line with nothing to decode.
std::string_view nmea_text(std::string_view line) noexcept {
    return trim_end(codec::iec450::strip_udpbc_header(line));
}

bool nmea_skips(std::string_view text) noexcept {
    return text.empty() || text[0] == '#';
}

}  // namespace

LogDecoder::LogDecoder(LogDecoderOptions options)
    : options_(std::move(options)),
      format_(options_.format),
      ais_(codec::ais::AssemblerOptions{}, options_.sentence),
      printer_(options_.device) {}

void LogDecoder::line(std::string_view text, std::string& out_text) {
    json::Writer out{out_text};
    const std::uint64_t number = ++lines_;
    switch (format_) {
        case LogFormat::nmea:
            nmea_line(text, number, out);
            return;
        case LogFormat::candump:
            candump_line(text, number, out);
            return;
        case LogFormat::automatic:
            break;
    }
    // Undecided: blank lines, comments and candump's header decide nothing.
    const std::string_view t = trim_end(text);
    const std::size_t first = t.find_first_not_of(" \t");
    if (first != std::string_view::npos && t[first] != '#') {
        const auto frame = codec::candump::parse_line(t);
        if (!frame || *frame) {
            decided(frame ? LogFormat::candump : LogFormat::nmea, out);
            line_at(text, number, out);
            return;
        }
    }
    if (!nmea_skips(nmea_text(text))) held_.emplace_back(number, std::string{text});
}

void LogDecoder::finish(std::string& out_text) {
    json::Writer out{out_text};
    // A log of nothing but comments and headers is read as NMEA 0183, as wake-decode did.
    if (format_ == LogFormat::automatic) decided(LogFormat::nmea, out);
}

void LogDecoder::decided(LogFormat format, json::Writer& out) {
    format_ = format;
    if (format == LogFormat::nmea) {
        for (const auto& [number, text] : held_) nmea_line(text, number, out);
    }
    // candump skips every held line: each is blank, a comment or the header.
    held_.clear();
    held_.shrink_to_fit();
}

void LogDecoder::line_at(std::string_view text, std::uint64_t number, json::Writer& out) {
    if (format_ == LogFormat::candump) {
        candump_line(text, number, out);
    } else {
        nmea_line(text, number, out);
    }
}

void LogDecoder::reject(codec::Error reason, std::uint64_t number, json::Writer& out) {
    ++rejected_total_;
    ++rejected_[static_cast<std::size_t>(reason)];
    write_error_json(out, reason, number);
    out.put('\n');
}

void LogDecoder::nmea_line(std::string_view text, std::uint64_t number, json::Writer& out) {
    const std::string_view line = nmea_text(text);
    if (nmea_skips(line)) return;
    // Most lines have no tag block: the splitter's result (a dozen fields) only for those that
    // do.
    std::string_view source;
    std::string_view sentence = line;
    if (line[0] == '\\') {
        const codec::Result<codec::iec450::Tagged> tagged = codec::iec450::split_tag_block(line);
        if (!tagged) return reject(tagged.error(), number, out);
        source = tagged->tags.source;
        sentence = tagged->sentence;
    }
    sentence = codec::nmea::without_log_suffix(sentence);
    if (!sentence.empty() && sentence[0] == '!') {
        const auto decoded = ais_.push(sentence, 0.0);
        if (!decoded) return reject(decoded.error(), number, out);
        if (decoded->has_value() && printer_.print(**decoded, out)) {
            out.put('\n');
            ++decoded_;
        }
        return;
    }
    const auto observation = codec::nmea::parse(sentence, options_.sentence);
    if (!observation) return reject(observation.error(), number, out);
    write_nmea_json(out, *observation, source);
    out.put('\n');
    ++decoded_;
}

void LogDecoder::candump_line(std::string_view text, std::uint64_t number, json::Writer& out) {
    const auto line = codec::candump::parse_line(text);
    if (!line) return reject(line.error(), number, out);
    if (!*line) return;  // blank, a comment, the header
    const codec::candump::Line& l = **line;
    if (l.time_s) last_stamp_s_ = *l.time_s;
    const auto r = n2k_.decode_frame(l.frame, last_stamp_s_, &fields_);
    const codec::n2k::CanId id = codec::n2k::parse_can_id(l.frame.id);
    if (!r) {
        // A message that carries nothing waked keeps (every field not available, a GNSS fix
        // of "no GNSS") is still a message: analyzerjs prints it with what is available, and
        // so does this, so that both print one object per message.
        if (r.error() == codec::Error::empty_field || r.error() == codec::Error::invalid_status) {
            write_n2k_json(out, id, l.time_s, fields_);
            out.put('\n');
            ++decoded_;
            return;
        }
        return reject(r.error(), number, out);
    }
    if (!*r) return;  // a fast packet waiting for more frames
    write_n2k_json(out, id, l.time_s, fields_, (*r)->dropped);
    out.put('\n');
    ++decoded_;
}

}  // namespace wake::decode
