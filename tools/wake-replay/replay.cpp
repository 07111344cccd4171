// wake-replay's parts; see replay.hpp.
#include "replay.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "ingest/can_socket.hpp"

namespace wake::replay_tool {

namespace {

constexpr std::size_t block_bytes = std::size_t{1} << 20;

}  // namespace

common::SetupResult<LineReader> LineReader::open(const std::string& path) {
    if (path == "-") return LineReader{stdin, false};
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) {
        return common::SetupError{"cannot read " + path, common::SetupError::Kind::unreadable};
    }
    return LineReader{file, true};
}

LineReader::LineReader(std::FILE* file, bool owned)
    : file_(file), owned_(owned), buffer_(block_bytes) {
    struct stat st {};
    if (::fstat(::fileno(file_), &st) == 0 && S_ISREG(st.st_mode)) {
        size_ = static_cast<std::uint64_t>(st.st_size);
    }
}

LineReader::LineReader(LineReader&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      owned_(std::exchange(other.owned_, false)),
      error_(other.error_),
      eof_(other.eof_),
      skipping_(other.skipping_),
      buffer_(std::move(other.buffer_)),
      begin_(other.begin_),
      end_(other.end_),
      position_(other.position_),
      size_(other.size_) {}

LineReader::~LineReader() {
    if (owned_) std::fclose(file_);
}

bool LineReader::next(std::string_view& line) {
    if (file_ == nullptr) return false;
    for (;;) {
        const char* start = buffer_.data() + begin_;
        const auto* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
        if (skipping_) {
            // The rest of a line longer than the buffer: dropped up to its newline.
            const std::size_t drop =
                nl != nullptr ? static_cast<std::size_t>(nl - start) + 1 : end_ - begin_;
            begin_ += drop;
            position_ += drop;
            if (nl != nullptr) skipping_ = false;
            if (nl != nullptr) continue;
        } else if (nl != nullptr || (eof_ && begin_ < end_) ||
                   (begin_ == 0 && end_ == buffer_.size())) {
            // A whole line, the last one without its newline, or the first block_bytes of a
            // line that long (handed out as it is, for the caller to refuse; the rest skipped).
            const std::size_t n =
                nl != nullptr ? static_cast<std::size_t>(nl - start) : end_ - begin_;
            line = std::string_view{start, n};
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            const std::size_t taken = nl != nullptr ? n + 1 : n;
            skipping_ = nl == nullptr && !eof_;
            begin_ += taken;
            position_ += taken;
            return true;
        }
        if (eof_) return false;
        // Keep the partial line and read more after it.
        std::memmove(buffer_.data(), start, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
        const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_);
        end_ += got;
        if (got == 0) {
            if (std::ferror(file_) != 0) {
                error_ = true;
                return false;
            }
            eof_ = true;
        }
    }
}

bool LineReader::rewind() {
    if (file_ == nullptr || file_ == stdin) return false;
    if (std::fseek(file_, 0, SEEK_SET) != 0) return false;
    std::clearerr(file_);
    begin_ = end_ = 0;
    eof_ = false;
    skipping_ = false;
    position_ = 0;
    return true;
}

common::SetupResult<> InterfaceMap::add_assignment(std::string_view text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos) {
        return common::SetupError{"expected TARGET=SOURCE (vcan0=can0), got '" + std::string{text} +
                                  "'"};
    }
    const std::string target{text.substr(0, eq)};
    const std::string source{text.substr(eq + 1)};
    for (const std::string& name : {target, source}) {
        if (!ingest::can::valid_interface_name(name)) {
            return common::SetupError{"'" + name + "' is not an interface name"};
        }
    }
    for (const auto& [t, s] : assignments_) {
        if (s == source) {
            return common::SetupError{"interface " + source + " is assigned twice"};
        }
    }
    assignments_.emplace_back(target, source);
    return {};
}

std::optional<std::string_view> InterfaceMap::target(std::string_view logged) const {
    if (all_) return std::string_view{*all_};
    if (assignments_.empty()) {
        if (logged.empty()) return std::nullopt;  // the old form names no interface
        return logged;
    }
    for (const auto& [t, s] : assignments_) {
        if (s == logged) return std::string_view{t};
    }
    return std::nullopt;
}

std::vector<std::string> InterfaceMap::targets() const {
    std::vector<std::string> out;
    if (all_) out.push_back(*all_);
    for (const auto& [t, s] : assignments_) {
        if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
    }
    return out;
}

bool DatagramBatcher::fits(std::string_view line) const noexcept {
    return lines_ == 0 || text_.size() + line.size() + 2 <= max_bytes_;
}

void DatagramBatcher::add(std::string_view line) {
    text_.append(line);
    text_.append("\r\n");
    ++lines_;
}

std::uint64_t Summary::rejected_total() const noexcept {
    std::uint64_t n = 0;
    for (const auto r : rejected) n += r;
    return n;
}

std::string summary_line(const Summary& s, std::string_view sent_word) {
    const auto rate =
        s.seconds > 0.0
            ? static_cast<std::uint64_t>(std::llround(static_cast<double>(s.frames) / s.seconds))
            : std::uint64_t{0};
    char head[160];
    std::snprintf(head, sizeof head, "wake-replay: %llu frames in %.2f s (%llu/s), %llu %s",
                  static_cast<unsigned long long>(s.frames), s.seconds,
                  static_cast<unsigned long long>(rate), static_cast<unsigned long long>(s.sent),
                  std::string{sent_word}.c_str());
    std::string out = head;
    if (s.datagrams > 0) out += " in " + std::to_string(s.datagrams) + " datagrams";
    if (s.decoded > 0) out += ", " + std::to_string(s.decoded) + " decoded";
    if (s.skipped > 0)
        out += ", " + std::to_string(s.skipped) + " skipped (interface not assigned)";
    if (s.send_errors > 0) out += ", " + std::to_string(s.send_errors) + " send errors";
    out += ", " + std::to_string(s.rejected_total()) + " rejected";
    std::string reasons;
    for (std::size_t i = 0; i < s.rejected.size(); ++i) {
        if (s.rejected[i] == 0) continue;
        if (!reasons.empty()) reasons += ", ";
        reasons += std::string{codec::error_name(static_cast<codec::Error>(i))} + " " +
                   std::to_string(s.rejected[i]);
    }
    if (!reasons.empty()) out += " (" + reasons + ")";
    if (const std::uint64_t jumps = s.clock_jumps_forward + s.clock_jumps_backward; jumps > 0) {
        out += ", " + std::to_string(jumps) + (jumps == 1 ? " clock jump" : " clock jumps") +
               " (forward " + std::to_string(s.clock_jumps_forward) + ", backward " +
               std::to_string(s.clock_jumps_backward) + ")";
    }
    return out;
}

std::string progress_line(std::uint64_t position, std::uint64_t size, std::uint64_t frames,
                          double rate_per_s, int width) {
    std::string out;
    if (size > 0) {
        const double done =
            std::clamp(static_cast<double>(position) / static_cast<double>(size), 0.0, 1.0);
        const int filled = static_cast<int>(std::floor(done * width));
        out += '[';
        out.append(static_cast<std::size_t>(filled), '#');
        out.append(static_cast<std::size_t>(width - filled), '.');
        char pct[16];
        std::snprintf(pct, sizeof pct, "] %3d%%  ", static_cast<int>(std::floor(done * 100.0)));
        out += pct;
    }
    char tail[64];
    std::snprintf(tail, sizeof tail, "%llu frames  %.0f/s", static_cast<unsigned long long>(frames),
                  rate_per_s);
    out += tail;
    return out;
}

}  // namespace wake::replay_tool
