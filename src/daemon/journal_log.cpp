// waked's log lines for the journal; see journal_log.hpp.
#include "daemon/journal_log.hpp"

#include <sys/stat.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <charconv>
#include <cstdlib>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace wake::daemon {

namespace {

/// The pattern flag %* : the line's journal priority prefix.
class PriorityFlag : public spdlog::custom_flag_formatter {
public:
    void format(const spdlog::details::log_msg& msg, const std::tm&,
                spdlog::memory_buf_t& dest) override {
        const std::string_view prefix = journal_priority(msg.level);
        dest.append(prefix.data(), prefix.data() + prefix.size());
    }
    [[nodiscard]] std::unique_ptr<custom_flag_formatter> clone() const override {
        return std::make_unique<PriorityFlag>();
    }
};

bool read_decimal(std::string_view text, std::uint64_t& value) noexcept {
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return !text.empty() && ec == std::errc{} && ptr == end;
}

}  // namespace

bool journal_stream_names(std::string_view journal_stream, std::uint64_t device,
                          std::uint64_t inode) noexcept {
    const std::size_t colon = journal_stream.find(':');
    if (colon == std::string_view::npos) return false;
    std::uint64_t d = 0;
    std::uint64_t i = 0;
    return read_decimal(journal_stream.substr(0, colon), d) &&
           read_decimal(journal_stream.substr(colon + 1), i) && d == device && i == inode;
}

bool stderr_is_journal() noexcept {
    const char* value = std::getenv("JOURNAL_STREAM");
    if (value == nullptr) return false;
    struct stat st {};
    if (::fstat(STDERR_FILENO, &st) != 0) return false;
    return journal_stream_names(value, static_cast<std::uint64_t>(st.st_dev),
                                static_cast<std::uint64_t>(st.st_ino));
}

std::string_view journal_priority(spdlog::level::level_enum level) noexcept {
    switch (level) {
        case spdlog::level::critical:
            return SD_CRIT;
        case spdlog::level::err:
            return SD_ERR;
        case spdlog::level::warn:
            return SD_WARNING;
        case spdlog::level::info:
            return SD_INFO;
        case spdlog::level::trace:
        case spdlog::level::debug:
            return SD_DEBUG;
        case spdlog::level::off:
        case spdlog::level::n_levels:
            break;
    }
    return SD_INFO;
}

std::shared_ptr<spdlog::logger> make_stderr_logger(const std::string& name, bool journal) {
    if (!journal) return spdlog::stderr_color_mt(name);
    auto logger = spdlog::stderr_logger_mt(name);
    // No time and no logger name: the journal stamps each line and names the unit itself.
    auto formatter = std::make_unique<spdlog::pattern_formatter>();
    formatter->add_flag<PriorityFlag>('*').set_pattern("%*%v");
    logger->set_formatter(std::move(formatter));
    return logger;
}

void log_to_spdlog(net::LogLevel level, std::string_view line) {
    switch (level) {
        case net::LogLevel::debug:
            spdlog::debug("{}", line);
            break;
        case net::LogLevel::info:
            spdlog::info("{}", line);
            break;
        case net::LogLevel::warn:
            spdlog::warn("{}", line);
            break;
        case net::LogLevel::error:
            spdlog::error("{}", line);
            break;
    }
}

}  // namespace wake::daemon
