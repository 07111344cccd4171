// Modbus master over libmodbus; see modbus_client.hpp.
#include "ingest/modbus_client.hpp"

#include <modbus/modbus.h>
#include <sys/socket.h>

#include <cerrno>
#include <cmath>

namespace wake::ingest::modbus {

std::string Endpoint::describe() const {
    if (rtu) return "modbus-rtu:" + device;
    const bool v6 = host.find(':') != std::string::npos;
    return "modbus-tcp://" + (v6 ? "[" + host + "]" : host) + ":" + port;
}

Client::~Client() {
    close();
}

void Client::close() noexcept {
    if (ctx_ == nullptr) return;
    {
        const std::lock_guard lock{socket_mutex_};
        socket_ = -1;
        modbus_close(ctx_);
    }
    modbus_free(ctx_);
    ctx_ = nullptr;
}

bool Client::connect(const Endpoint& e, double response_timeout_s) {
    close();
    interrupted_.store(false, std::memory_order_release);
    rtu_ = e.rtu;
    ctx_ = e.rtu ? modbus_new_rtu(e.device.c_str(), e.baud, e.parity, e.data_bits, e.stop_bits)
                 : modbus_new_tcp_pi(e.host.c_str(), e.port.c_str());
    if (ctx_ == nullptr) {
        error_ = modbus_strerror(errno);
        return false;
    }
    const double whole = std::floor(response_timeout_s);
    const auto sec = static_cast<std::uint32_t>(whole);
    const auto usec = static_cast<std::uint32_t>((response_timeout_s - whole) * 1e6);
    modbus_set_response_timeout(ctx_, sec, usec);
    // Bytes of one answer follow each other closely; a gap this long inside one is a timeout.
    modbus_set_byte_timeout(ctx_, sec, usec);
    // Recovery (reconnecting, flushing) is the source's, with its own backoff and counters.
    modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);
    if (modbus_set_slave(ctx_, e.unit) != 0 || modbus_connect(ctx_) != 0) {
        error_ = modbus_strerror(errno);
        modbus_free(ctx_);
        ctx_ = nullptr;
        return false;
    }
    {
        const std::lock_guard lock{socket_mutex_};
        socket_ = modbus_get_socket(ctx_);
    }
    // interrupt() may have come while connecting.
    if (interrupted_.load(std::memory_order_acquire)) {
        close();
        error_ = "interrupted";
        return false;
    }
    error_.clear();
    return true;
}

Outcome Client::classify(int err) {
    error_ = modbus_strerror(err);
    if (err >= EMBXILFUN && err <= EMBXGTAR) {
        exception_code_ = err - MODBUS_ENOBASE;
        return Outcome::exception;
    }
    switch (err) {
        case ETIMEDOUT:
            return Outcome::timeout;
        case EMBBADCRC:
            return Outcome::crc_error;
        case EMBBADDATA:
        case EMBBADEXC:
        case EMBUNKEXC:
        case EMBMDATA:
        case EMBBADSLAVE:
            return Outcome::bad_response;
        default:
            return Outcome::link_error;
    }
}

Outcome Client::read(const codec::modbus::Range& range, std::vector<std::uint16_t>& out) {
    if (ctx_ == nullptr || interrupted_.load(std::memory_order_acquire)) {
        error_ = "not connected";
        return Outcome::link_error;
    }
    out.resize(range.count);
    int n = -1;
    errno = 0;
    switch (range.table) {
        case codec::modbus::Table::holding:
            n = modbus_read_registers(ctx_, range.address, range.count, out.data());
            break;
        case codec::modbus::Table::input:
            n = modbus_read_input_registers(ctx_, range.address, range.count, out.data());
            break;
        case codec::modbus::Table::coils:
            bits_.resize(range.count);
            n = modbus_read_bits(ctx_, range.address, range.count, bits_.data());
            if (n == range.count) {
                for (std::size_t i = 0; i < bits_.size(); ++i) out[i] = bits_[i] != 0 ? 1 : 0;
            }
            break;
    }
    if (n == range.count) return Outcome::ok;
    if (n >= 0) {
        error_ = "answer of " + std::to_string(n) + " values for " + std::to_string(range.count);
        return Outcome::bad_response;
    }
    return classify(errno);
}

void Client::flush() noexcept {
    if (ctx_ != nullptr) (void)modbus_flush(ctx_);
}

void Client::interrupt() noexcept {
    interrupted_.store(true, std::memory_order_release);
    // A blocked select() on the socket returns at once; the descriptor stays open (and owned by
    // the context) until close().
    const std::lock_guard lock{socket_mutex_};
    if (socket_ >= 0 && !rtu_) (void)::shutdown(socket_, SHUT_RDWR);
}

}  // namespace wake::ingest::modbus
