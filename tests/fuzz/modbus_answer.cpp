// Fuzz target: the checks a Modbus master runs on every answer (codec::check_tcp_answer and
// check_rtu_answer), fed as modbus_client.cpp feeds them: the bytes so far, grown to the size
// each check asks for. A size past the largest answer, a `more` that asks for no more, or data
// of another length than the request's would be a bug: the target traps.
#include <algorithm>

#include "codec/modbus_frame.hpp"
#include "fuzz_support.hpp"

namespace mb = wake::codec::modbus;

namespace {

template <class Check>
void feed(const mb::Request& q, std::span<const std::uint8_t> stream, Check check) {
    std::size_t have = 0;
    for (;;) {
        const mb::AnswerCheck c = check(q, stream.first(have));
        if (c.size > mb::max_answer_bytes) __builtin_trap();
        if (c.step != mb::AnswerCheck::Step::more) {
            if (c.size > have) __builtin_trap();
            if (c.step == mb::AnswerCheck::Step::data) {
                if (c.data.size() != mb::answer_data_bytes(q)) __builtin_trap();
                std::uint16_t out[2000];
                mb::unpack_answer(q, c.data, std::span{out, q.count});
                wake::fuzz::consume(out[0]);
            }
            wake::fuzz::consume(c.exception_code);
            return;
        }
        if (c.size <= have) __builtin_trap();
        if (c.size > stream.size()) return;  // the slave said no more: a timeout
        have = c.size;
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // Three bytes choose the request: table, a count (1..125 registers, 1..2000 coils), unit.
    if (size < 3) return 0;
    const auto table = static_cast<mb::Table>(data[0] % 3);
    const std::uint16_t most =
        table == mb::Table::coils ? mb::max_coils_per_read : mb::max_registers_per_read;
    const auto count = static_cast<std::uint16_t>(1 + data[1] % most);
    const mb::Request q = mb::read_request({table, 0, count}, data[2], 7);
    const std::span<const std::uint8_t> stream{data + 3, size - 3};
    feed(q, stream, mb::check_tcp_answer);
    feed(q, stream, mb::check_rtu_answer);
    return 0;
}
