// candump logs as a source; see candump_source.hpp.
#include "ingest/candump_source.hpp"

#include <charconv>
#include <limits>

#include <asio/post.hpp>

#include "codec/candump.hpp"
#include "config/toml_reader.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

std::optional<CandumpPlay> parse_candump_uri(std::string_view text, std::string* error) {
    const auto fail = [&](std::string why) -> std::optional<CandumpPlay> {
        if (error != nullptr) *error = std::move(why);
        return std::nullopt;
    };
    uri::Parsed parsed = uri::parse(text);
    if (!parsed.uri || parsed.uri->scheme != "candump" || parsed.uri->has_authority) {
        return fail(parsed.uri ? "expected candump:PATH[?speed=X|max][&loop=N|i]"
                               : std::move(parsed.error));
    }
    const uri::Uri& u = *parsed.uri;
    CandumpPlay p;
    p.path = u.path;
    for (const auto& [key, value] : u.query) {
        if (key == "speed") {
            if (value == "max") {
                p.speed.reset();
                continue;
            }
            double s = 0.0;
            const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), s);
            if (ec != std::errc{} || end != value.data() + value.size() || !(s > 0.0) || s > 1e6) {
                return fail("speed '" + value + "' is not a number above 0 or max");
            }
            p.speed = s;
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
            return fail("unknown option '" + key + "' (speed, loop)");
        }
    }
    return p;
}

namespace {

struct NoOptions final : SourceOptions {};

class CandumpKind final : public SourceKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "candump"; }
    [[nodiscard]] std::string_view form() const noexcept override {
        return "candump:PATH[?speed=X|max][&loop=N|i]";
    }
    [[nodiscard]] std::string check_uri(std::string_view uri) const override {
        std::string why;
        return parse_candump_uri(uri, &why) ? std::string{} : why;
    }
    [[nodiscard]] std::shared_ptr<const SourceOptions> read_options(
        config::TableReader* /*table: no keys of its own*/) const override {
        return std::make_shared<NoOptions>();
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions&,
                                               SourceContext context) const override {
        return std::make_unique<CandumpSource>(uri, std::move(context.executor),
                                               std::move(context.sink), std::move(context.clock));
    }
};

}  // namespace

const SourceKind& candump_source_kind() {
    static const CandumpKind kind;
    return kind;
}

CandumpSource::CandumpSource(std::string uri, asio::any_io_executor executor, ObservationSink sink,
                             Clock clock)
    : uri_(std::move(uri)),
      play_(parse_candump_uri(uri_, nullptr).value_or(CandumpPlay{})),
      timer_(executor),
      sink_(std::move(sink)),
      clock_(std::move(clock)) {}

CandumpSource::~CandumpSource() {
    stop();
}

std::error_code CandumpSource::start() {
    if (!parse_candump_uri(uri_, nullptr)) return std::make_error_code(std::errc::invalid_argument);
    in_.open(play_.path, std::ios::binary);
    if (!in_) return std::make_error_code(std::errc::no_such_file_or_directory);
    state_ = SourceState::live;
    asio::post(timer_.get_executor(), [this] { step(); });
    return {};
}

void CandumpSource::stop() noexcept {
    timer_.cancel();
    if (state_ == SourceState::live) state_ = SourceState::stopped;
}

std::string CandumpSource::state_reason() const {
    const std::lock_guard lock{reason_mutex_};
    return reason_;
}

void CandumpSource::finish(std::string reason) {
    {
        const std::lock_guard lock{reason_mutex_};
        reason_ = std::move(reason);
    }
    state_ = SourceState::stopped;
}

CandumpSource::Read CandumpSource::read_line() {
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

void CandumpSource::step() {
    if (state_ != SourceState::live) return;
    // A bounded number of lines per turn, so that stop() and whatever else shares the thread
    // get their turn even at speed=max.
    constexpr int max_per_turn = 256;
    for (int n = 0; n < max_per_turn; ++n) {
        if (!line_pending_) {
            const Read r = read_line();
            if (r == Read::end) {
                ++plays_done_;
                if (in_.bad()) {
                    counters_.add_receive_error();
                    finish("read error in " + play_.path);
                    return;
                }
                if (lines_this_play_ == 0) {
                    finish("no frames in " + play_.path);
                    return;
                }
                if (play_.plays != 0 && plays_done_ >= play_.plays) {
                    finish("end of file (" + std::to_string(plays_done_) + " play" +
                           (plays_done_ == 1 ? "" : "s") + ")");
                    return;
                }
                in_.clear();
                in_.seekg(0);
                first_stamp_.reset();
                lines_this_play_ = 0;
                continue;
            }
            if (r == Read::too_long) {
                // Longer than any candump line (a CAN FD frame's is under 200 bytes).
                counters_.add_datagram(max_line_bytes);
                counters_.add_reject(codec::Error::bad_frame);
                counters_.add_line();
                ++lines_this_play_;
                continue;
            }
            line_pending_ = true;
        }
        const auto parsed = codec::candump::parse_line(line_);
        if (parsed && !*parsed) {  // nothing to read on it
            line_pending_ = false;
            continue;
        }
        if (parsed && (*parsed)->time_s && play_.speed) {
            const double t = *(*parsed)->time_s;
            const auto now = std::chrono::steady_clock::now();
            if (!first_stamp_) {
                first_stamp_ = t;
                first_played_ = now;
            }
            const auto due =
                first_played_ +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(std::max(0.0, t - *first_stamp_) / *play_.speed));
            if (due > now) {
                timer_.expires_at(due);
                timer_.async_wait([this](const std::error_code& ec) {
                    if (!ec) step();
                });
                return;
            }
        }
        line_pending_ = false;
        ++lines_this_play_;
        const double now = clock_();
        counters_.add_datagram(line_.size());
        if (!parsed) {
            counters_.add_reject(parsed.error());
        } else {
            const codec::candump::Line& l = **parsed;
            if (l.time_s) last_stamp_ = *l.time_s;
            auto r = decoder_.decode_frame(l.frame, last_stamp_);
            if (!r) {
                counters_.add_reject(r.error());
            } else if (!*r) {
                counters_.add_fragment();
            } else {
                counters_.add_observation((*r)->sentence);
                sink_(std::move(**r), now);
            }
        }
        counters_.add_line();
    }
    asio::post(timer_.get_executor(), [this] { step(); });
}

}  // namespace wake::ingest
