// Logs as sources; see log_source.hpp.
#include "ingest/log_source.hpp"

#include <algorithm>
#include <charconv>
#include <limits>
#include <memory>

#include <asio/post.hpp>

#include "codec/candump.hpp"
#include "codec/framing.hpp"
#include "config/toml_reader.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

common::SetupResult<LogPlay> parse_log_uri(std::string_view text) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    LogPlay p;
    if (u.scheme == "candump") {
        p.format = LogFormat::candump;
    } else if (u.scheme == "file") {
        p.format = LogFormat::nmea;
    } else {
        return fail("expected candump:PATH or file:PATH");
    }
    if (u.has_authority) {
        return fail("expected " + u.scheme + ":PATH (no //: a relative or absolute path)");
    }
    p.path = u.path;
    const auto number = [](std::string_view v, double& out) {
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
        return ec == std::errc{} && end == v.data() + v.size() && out > 0.0 && out <= 1e6;
    };
    for (const auto& [key, value] : u.query) {
        if (key == "speed") {
            if (value == "max") {
                p.speed.reset();
                continue;
            }
            double s = 0.0;
            if (!number(value, s))
                return fail("speed '" + value + "' is not a number above 0 or max");
            p.speed = s;
        } else if (key == "rate" && p.format == LogFormat::nmea) {
            double r = 0.0;
            if (!number(value, r))
                return fail("rate '" + value + "' is not a number of lines a second above 0");
            p.rate = r;
        } else if (key == "loop") {
            if (value == "i") {
                p.plays = 0;
                continue;
            }
            std::uint64_t n = 0;
            const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
            if (ec != std::errc{} || end != value.data() + value.size() || n == 0) {
                return fail("loop '" + value + "' is not a count of plays from 1, or i");
            }
            p.plays = n;
        } else {
            return fail("unknown option '" + key + "' (" +
                        (p.format == LogFormat::nmea ? "speed, rate, loop" : "speed, loop") + ")");
        }
    }
    return p;
}

namespace {

struct LogOptions final : SourceOptions {
    bool own_key_by_address = false;
};

class LogKind final : public SourceKind {
public:
    LogKind(std::string_view scheme, std::string_view form) : scheme_(scheme), form_(form) {}
    [[nodiscard]] std::string_view scheme() const noexcept override { return scheme_; }
    [[nodiscard]] std::string_view form() const noexcept override { return form_; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_log_uri(uri));
    }
    /// candump: `own_key_by_address` (default false): each sender on the bus its own ship,
    /// OWN_KEY/ADDRESS, where one bus carries several (a simulator's, say). file: none.
    [[nodiscard]] common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const override {
        config::TableReader* table = setting.table;
        auto o = std::make_shared<LogOptions>();
        if (table != nullptr && scheme_ == "candump") {
            if (common::SetupResult<> read =
                    table->flag("own_key_by_address", o->own_key_by_address).status();
                !read) {
                return std::move(read).error();
            }
        }
        return std::shared_ptr<const SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions& options,
                                               SourceContext context) const override {
        const auto* o = dynamic_cast<const LogOptions*>(&options);
        return std::make_unique<LogSource>(uri, std::move(context.executor),
                                           std::move(context.sink), std::move(context.clock),
                                           o != nullptr && o->own_key_by_address, context.stepped);
    }

private:
    std::string_view scheme_;
    std::string_view form_;
};

}  // namespace

const SourceKind& candump_source_kind() {
    static const LogKind kind{"candump", "candump:PATH[?speed=X|max][&loop=N|i]"};
    return kind;
}

const SourceKind& file_source_kind() {
    static const LogKind kind{"file", "file:PATH[?speed=X|max][&rate=N][&loop=N|i]"};
    return kind;
}

LogSource::LogSource(std::string uri, asio::any_io_executor executor, ObservationSink sink,
                     Clock clock, bool own_key_by_address, bool stepped)
    : SourceBase(std::move(uri), std::move(sink), std::move(clock)),
      own_key_by_address_(own_key_by_address),
      stepped_(stepped),
      play_(parse_log_uri(this->uri()).value_or(LogPlay{})),
      // `rate` gives stamps in seconds already: speed=max still plays without waiting.
      pacer_(play_.rate && play_.speed ? std::optional<double>{1.0} : play_.speed),
      timer_(executor) {}

LogSource::~LogSource() {
    stop();
}

std::error_code LogSource::open_feed() {
    if (!parse_log_uri(uri())) return std::make_error_code(std::errc::invalid_argument);
    in_.open(play_.path, std::ios::binary);
    if (!in_) return std::make_error_code(std::errc::no_such_file_or_directory);
    set_live();
    // Stepped, the daemon's clock pulls the lines (advance_to); otherwise they play by themselves.
    if (!stepped_) asio::post(timer_.get_executor(), [this] { step(); });
    return {};
}

void LogSource::stop() noexcept {
    timer_.cancel();
    // At its end it is stopped already, with the reason that says so.
    if (state() == SourceState::live) set_state(SourceState::stopped);
}

void LogSource::finish(std::string reason) {
    set_state(SourceState::stopped, std::move(reason));
}

LogSource::Read LogSource::read_line() {
    line_.resize(max_line_bytes + 1);
    in_.getline(line_.data(), static_cast<std::streamsize>(line_.size()));
    const auto n = static_cast<std::size_t>(in_.gcount());
    if (in_.eof() && n == 0) return Read::end;
    if (in_.fail() && !in_.eof()) {  // no newline within the buffer
        in_.clear();
        in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        return Read::too_long;
    }
    if (in_.bad()) return Read::end;
    // gcount counts the newline taken off, which getline does not store.
    line_.resize(n > 0 && !in_.eof() ? n - 1 : n);
    if (in_.eof()) in_.clear(std::ios::eofbit);
    return Read::line;
}

void LogSource::rewind() {
    in_.clear();
    in_.seekg(0);
    // The log's clock goes on from the end of this play.
    pacer_.restart();
    day_.reset();
    lines_this_play_ = 0;
}

double LogSource::place(double stamp_s) {
    const double at = pacer_.place(stamp_s);
    const LogTimeline& t = pacer_.timeline();
    clock_jumps_.set(t.jumps(LogTimeline::Direction::forward),
                     t.jumps(LogTimeline::Direction::backward));
    return at;
}

bool LogSource::prepare() {
    if (play_.format == LogFormat::candump) {
        auto parsed = codec::candump::parse_line(line_);
        if (parsed && !*parsed) return false;  // blank, comment, header
        if (!parsed) {
            pending_.emplace(Pending{std::nullopt, parsed.error(), line_.size()});
            return true;
        }
        const codec::candump::Line& l = **parsed;
        if (l.time_s) last_stamp_ = *l.time_s;
        auto r = n2k_.decode_frame(l.frame, last_stamp_);
        counters().set_fast_packets(n2k_.fast_packet_stats());
        if (own_key_by_address_ && r && *r) key_own_ship_by_address(**r);
        const std::optional<double> at = l.time_s ? std::optional{place(*l.time_s)} : std::nullopt;
        pending_.emplace(Pending{at, std::move(r), line_.size()});
        return true;
    }
    const std::string_view line = codec::nmea::without_log_suffix(line_);
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') return false;
    auto r = nmea_.decode_line(line.substr(first), last_stamp_);
    counters().set_ais(nmea_.ais_stats());
    std::optional<double> stamp;
    if (play_.rate) {
        stamp = static_cast<double>(lines_this_play_) / *play_.rate;
    } else if (r && *r && (*r)->utc_time_s_of_day) {
        stamp = day_.unwrap(*(*r)->utc_time_s_of_day);
    }
    std::optional<double> at;
    if (stamp) {
        last_stamp_ = *stamp;
        at = place(*stamp);
    }
    pending_.emplace(Pending{at, std::move(r), line_.size()});
    return true;
}

void LogSource::deliver() {
    Pending p = std::move(*pending_);
    pending_.reset();
    ++lines_this_play_;
    const double now = now_s();
    counters().add_datagram(p.bytes);
    if (!p.result) {
        counters().add_reject(p.result.error());
    } else if (!*p.result) {
        // A frame of a fast packet, or a fragment of an AIS message, waiting for the rest.
        if (play_.format == LogFormat::candump) {
            counters().add_fast_packet_frame();
        } else {
            counters().add_fragment();
        }
    } else {
        hand_on(std::move(**p.result), now);
    }
    counters().add_line();
}

bool LogSource::load_next() {
    while (!pending_) {
        const Read r = read_line();
        if (r == Read::end) {
            ++plays_done_;
            if (in_.bad()) {
                counters().add_receive_error();
                finish("read error in " + play_.path);
                return false;
            }
            if (lines_this_play_ == 0) {
                finish("nothing to play in " + play_.path);
                return false;
            }
            if (play_.plays != 0 && plays_done_ >= play_.plays) {
                finish("end of file (" + std::to_string(plays_done_) + " play" +
                       (plays_done_ == 1 ? "" : "s") + ")");
                return false;
            }
            rewind();
            continue;
        }
        if (r == Read::too_long) {
            pending_.emplace(Pending{std::nullopt, codec::Error::too_long, max_line_bytes});
        } else {
            (void)prepare();  // a line with nothing on it leaves pending_ empty
        }
    }
    return true;
}

void LogSource::step() {
    if (state() != SourceState::live) return;
    // A bounded number of lines per turn, so that stop() and whatever else shares the thread
    // get their turn even at speed=max.
    constexpr int max_per_turn = 256;
    for (int n = 0; n < max_per_turn; ++n) {
        if (!load_next()) return;
        if (pending_->at_s && pacer_.paced()) {
            const auto now = std::chrono::steady_clock::now();
            const auto due = pacer_.due_at(*pending_->at_s, now);
            if (due > now) {
                timer_.expires_at(due);
                timer_.async_wait([this](const std::error_code& ec) {
                    if (!ec) step();
                });
                return;
            }
        }
        deliver();
    }
    asio::post(timer_.get_executor(), [this] { step(); });
}

bool LogSource::advance_to(double log_s) {
    if (state() != SourceState::live) return false;
    for (;;) {
        if (!load_next()) return false;
        // The log's clock from its first stamp, each play continuing where the last ended.
        if (pending_->at_s && *pending_->at_s > log_s) return true;
        deliver();
    }
}

}  // namespace wake::ingest
