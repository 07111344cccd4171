// wake-replay's parts that need no bus or socket: reading a log a line at a time, which
// interface each candump frame goes to, how NMEA lines are grouped into datagrams, and the
// summary it ends with. Tested in tests/unit/replay.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/error.hpp"
#include "common/setup_error.hpp"

namespace wake::replay_tool {

/// Lines of a file (or stdin) read in large blocks: no stream per line. A line longer than a
/// block (1 MiB) is handed out cut to it, the rest skipped, so memory stays bounded whatever
/// the file holds; no log line of candump or NMEA comes near it, and the cut one is refused.
class LineReader {
public:
    /// `path` "-" is stdin; refused ("cannot read PATH", kind unreadable) when it cannot be
    /// opened.
    [[nodiscard]] static common::SetupResult<LineReader> open(const std::string& path);
    ~LineReader();
    // Movable, so that open() can hand it out; the moved-from reader owns no file.
    LineReader(LineReader&& other) noexcept;
    LineReader& operator=(LineReader&&) = delete;
    LineReader(const LineReader&) = delete;
    LineReader& operator=(const LineReader&) = delete;

    /// The next line without its terminator (LF, CRLF) and whether there was one; the view
    /// lives until the next call. False at the end or on a read error (error() tells).
    bool next(std::string_view& line);
    [[nodiscard]] bool error() const noexcept { return error_; }
    /// Back to the first line (not for stdin).
    bool rewind();
    /// Bytes handed out so far this play, and the file's size (0 when unknown: stdin, a pipe).
    [[nodiscard]] std::uint64_t position() const noexcept { return position_; }
    [[nodiscard]] std::uint64_t size() const noexcept { return size_; }

private:
    LineReader(std::FILE* file, bool owned);

    std::FILE* file_ = nullptr;
    bool owned_ = false;
    bool error_ = false;
    bool eof_ = false;
    bool skipping_ = false;  // the rest of a line cut to the buffer
    std::vector<char> buffer_;
    std::size_t begin_ = 0;
    std::size_t end_ = 0;
    std::uint64_t position_ = 0;
    std::uint64_t size_ = 0;
};

/// Where frames go on `--to can`: every frame onto one interface (`--to can://IF`), or each
/// onto the interface its log line names, renamed by canplayer-style assignments `TARGET=SOURCE`
/// (`vcan0=can0`: what was logged on can0 goes to vcan0); with assignments, frames of an
/// interface not assigned are skipped, as canplayer skips them.
class InterfaceMap {
public:
    /// Every frame onto `interface`.
    void send_all_to(std::string interface) { all_ = std::move(interface); }
    /// `TARGET=SOURCE`, or why it is not one.
    [[nodiscard]] common::SetupResult<> add_assignment(std::string_view text);
    /// The interface for a frame logged on `logged` (empty in candump's old form), or none:
    /// skip it.
    [[nodiscard]] std::optional<std::string_view> target(std::string_view logged) const;
    /// Every interface frames may go to, once each.
    [[nodiscard]] std::vector<std::string> targets() const;
    [[nodiscard]] bool sends_all() const noexcept { return all_.has_value(); }

private:
    std::optional<std::string> all_;
    std::vector<std::pair<std::string, std::string>> assignments_;  // target, source
};

/// NMEA lines bound for one UDP datagram: sentences due at the same instant go together, CRLF
/// after each, as Bridge Command sends its sentences of one update, up to `max_bytes`.
class DatagramBatcher {
public:
    explicit DatagramBatcher(std::size_t max_bytes = 1400) : max_bytes_(max_bytes) {}
    /// Whether `line` fits in the batch (an empty batch takes any line, even a longer one).
    [[nodiscard]] bool fits(std::string_view line) const noexcept;
    void add(std::string_view line);
    [[nodiscard]] bool empty() const noexcept { return lines_ == 0; }
    [[nodiscard]] std::string_view bytes() const noexcept { return text_; }
    [[nodiscard]] std::size_t lines() const noexcept { return lines_; }
    void clear() noexcept {
        text_.clear();
        lines_ = 0;
    }

private:
    std::size_t max_bytes_;
    std::string text_;
    std::size_t lines_ = 0;
};

/// What a replay did, for its last line.
struct Summary {
    std::uint64_t frames = 0;   ///< lines with a frame or a sentence on them, every play
    std::uint64_t sent = 0;     ///< frames or sentences put on the bus or the network
    std::uint64_t decoded = 0;  ///< --decode: objects printed for decoded PGNs or messages
    std::uint64_t skipped = 0;  ///< frames of an interface not assigned
    std::uint64_t datagrams = 0;
    std::array<std::uint64_t, codec::error_count> rejected{};
    std::uint64_t send_errors = 0;
    /// Stamps more than an hour from the one before, forward and back: played as if no time
    /// had passed (ingest/log_pacer.hpp).
    std::uint64_t clock_jumps_forward = 0;
    std::uint64_t clock_jumps_backward = 0;
    double seconds = 0.0;

    void reject(codec::Error e) noexcept { ++rejected[static_cast<std::size_t>(e)]; }
    [[nodiscard]] std::uint64_t rejected_total() const noexcept;
};

/// `wake-replay: 6026 frames in 0.42 s (14347/s), 6026 sent, 0 rejected` and the rejects by
/// reason ("(unsupported_pgn 3900, bad_frame 2)"); the decode and UDP figures, and the clock's
/// jumps ("2 clock jumps (forward 1, backward 1)"), when they count.
[[nodiscard]] std::string summary_line(const Summary& s, std::string_view sent_word);

/// The progress bar: `[#####.....]  43%  12345 frames  4567/s`, `width` characters of bar; the
/// percentage and bar only when the size is known.
[[nodiscard]] std::string progress_line(std::uint64_t position, std::uint64_t size,
                                        std::uint64_t frames, double rate_per_s, int width = 30);

}  // namespace wake::replay_tool
