// wake-decode: decodes a log of NMEA 0183 and AIS lines, or a candump log of an NMEA 2000 bus,
// to JSON, one object per message on stdout, so a recorded feed can be inspected, turned into
// a golden file, or compared with gpsd and canboat.
//
//   wake-decode [FILE|-] [--require-checksum] [--max-sentence-length N]
//
// What it prints for each line, and how it tells the two kinds of log apart: log_decoder.hpp.
// Everything goes to stdout so that it stays in input order. Exit status 0 unless the input
// cannot be read or the output cannot be written.
//
// The input is read in blocks of 1 MiB and split into lines here, and the JSON is built in one
// buffer written out a MiB at a time: per line there is no stream, no allocation for the line
// and no system call (docs/performance.md, "Decoders").
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "log_decoder.hpp"
#include "version/version.hpp"

namespace {

namespace codec = wake::codec;

constexpr std::size_t block_bytes = std::size_t{1} << 20;

/// Calls `on_line` with every line of `fd` (split at '\n', which is left off; a last line
/// without one counts too). False when a read fails. The buffer is left uninitialised, so a
/// small log touches only the pages it fills (zeroing 1 MiB was half of start-up).
template <class OnLine>
bool for_each_line(int fd, OnLine&& on_line) {
    std::size_t capacity = block_bytes;
    auto buf = std::make_unique_for_overwrite<char[]>(capacity);
    std::size_t have = 0;  // bytes in buf: the start of a line, then what was just read
    for (;;) {
        if (have == capacity) {  // a line longer than the buffer
            auto bigger = std::make_unique_for_overwrite<char[]>(2 * capacity);
            std::memcpy(bigger.get(), buf.get(), have);
            buf = std::move(bigger);
            capacity *= 2;
        }
        const ssize_t n = ::read(fd, buf.get() + have, capacity - have);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return false;
        if (n == 0) break;
        const char* data = buf.get();
        std::size_t begin = 0;
        std::size_t scan = have;  // the bytes before it hold no '\n'
        have += static_cast<std::size_t>(n);
        while (const auto* nl =
                   static_cast<const char*>(std::memchr(data + scan, '\n', have - scan))) {
            const auto end = static_cast<std::size_t>(nl - data);
            on_line(std::string_view{data + begin, end - begin});
            begin = scan = end + 1;
        }
        std::memmove(buf.get(), data + begin, have - begin);
        have -= begin;
    }
    if (have > 0) on_line(std::string_view{buf.get(), have});
    return true;
}

/// Writes all of `text` to `fd`; false on an error.
bool write_all(int fd, std::string_view text) {
    while (!text.empty()) {
        const ssize_t n = ::write(fd, text.data(), text.size());
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return false;
        text.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Decodes NMEA 0183 and AIS lines to JSON, one object per message; AIS as "
        "gpsdecode -j prints it"};
    app.set_version_flag("--version", wake::version::line("wake-decode"));
    std::string input = "-";
    codec::nmea::ParseOptions options;
    app.add_option("input", input, "log file, or - for stdin");
    app.add_flag("--require-checksum", options.require_checksum,
                 "reject sentences without *hh (no_checksum)");
    app.add_option("--max-sentence-length", options.max_sentence_length,
                   "longest sentence accepted, with $/! and CRLF (default 130, as gpsd; NMEA "
                   "0183 says 82)")
        ->check(CLI::Range(std::size_t{11}, std::size_t{4096}));
    CLI11_PARSE(app, argc, argv);

    const bool from_stdin = input == "-";
    const int fd = from_stdin ? STDIN_FILENO : ::open(input.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        std::fprintf(stderr, "wake-decode: cannot read %s\n", input.c_str());
        return 1;
    }
    wake::decode::LogDecoder decoder{
        {from_stdin ? "stdin" : input, options, wake::decode::LogFormat::automatic}};
    std::string out;
    out.reserve(2 * block_bytes);
    int write_error = 0;
    const auto flush = [&] {
        if (write_error == 0 && !write_all(STDOUT_FILENO, out)) write_error = errno;
        out.clear();
    };
    const bool read = for_each_line(fd, [&](std::string_view line) {
        decoder.line(line, out);
        if (out.size() >= block_bytes) flush();
    });
    decoder.finish(out);
    flush();
    if (!from_stdin) ::close(fd);
    if (!read) {
        std::fprintf(stderr, "wake-decode: cannot read %s\n", input.c_str());
        return 1;
    }
    if (write_error != 0) {
        std::fprintf(stderr, "wake-decode: cannot write stdout: %s\n", std::strerror(write_error));
        return 1;
    }
    return 0;
}
