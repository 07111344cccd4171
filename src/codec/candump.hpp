// Lines of can-utils' candump, in each form it writes (and canplayer reads):
//
//   (1502984866.421964) can0 09F112CC#FF725AFF7FFF7FFD   `candump -l` log (also -L), canplayer's
//                                                         input: `ID#DATA`, `ID#R` (remote
//                                                         request), `ID##FDATA` (CAN FD)
//   (000.000123)  can0  09F8027F   [8]  00 FC FF FF ...  the screen form, with or without the
//     can0  09F8027F   [8]  00 FC FF FF 00 00 FF FF      timestamp of -t
//   <0x18eeff01> [8] 05 a0 be 1c 00 a0 a0 c0            candump of can-utils 4.0 and older
//
// An identifier of 8 hex digits is extended (29 bits), of 3 standard (11 bits); an identifier
// with bit 29 set is an error frame (SocketCAN's CAN_ERR_FLAG), as candump prints one. Blank
// lines, `#` comments and the `interface = …` header of the old form are skipped. Pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "codec/n2k.hpp"
#include "codec/result.hpp"

namespace wake::codec::candump {

struct Line {
    std::optional<double> time_s;  ///< the `(seconds.micros)` stamp, when the line has one
    std::string interface;         ///< "can0"; empty in the old form
    n2k::CanFrame frame;
};

/// The latest stamp a line may carry: 2^32 s, 2106-02-07, where unsigned 32-bit Unix time
/// ends. candump stamps a frame with the kernel's receive time, seconds since 1970 (`-t a`, what
/// `-l` writes) or since its first frame or the frame before (`-t z`, `-t d`): never later than
/// the day it ran. A double still holds such a stamp to its microsecond (its spacing there is
/// 0.95 µs). A later one, `(10000000000.0)` say, is out_of_range.
inline constexpr double max_stamp_s = 4294967296.0;

/// The longest line read: 1,024 bytes, three times the longest candump writes (a CAN FD frame
/// of 64 bytes in the screen form with `-t a -a`: its stamp, interface and id, 192 characters
/// of bytes and 66 of ASCII, about 310). A longer line is too_long, before anything is parsed.
inline constexpr std::size_t max_line_bytes = 1024;

/// One line (no line terminator needed): a frame, an empty optional for a line with nothing
/// to read (blank, comment, header), or why not: too_long, out_of_range (a stamp beyond
/// max_stamp_s), bad_frame (anything else, a stamp that is not `(seconds.micros)` included).
[[nodiscard]] Result<std::optional<Line>> parse_line(std::string_view line);

/// The line `candump -l` would write for `frame` (canplayer reads it back).
[[nodiscard]] std::string format_log_line(double time_s, std::string_view interface,
                                          const n2k::CanFrame& frame);
/// The same with the stamp in whole microseconds, as the kernel's receive stamp truncated to
/// them is what candump prints (a double of today's Unix time is not exact to the microsecond).
[[nodiscard]] std::string format_log_line_us(std::uint64_t micros, std::string_view interface,
                                             const n2k::CanFrame& frame);

/// Whether `text` (the start of a file) looks like candump output in any of its forms: its
/// first line that is not blank or a comment parses as a frame.
[[nodiscard]] bool looks_like_candump(std::string_view text);

}  // namespace wake::codec::candump
