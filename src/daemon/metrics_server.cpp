// Metrics endpoint; see metrics_server.hpp.
#include "daemon/metrics_server.hpp"

#include "metrics/registry.hpp"

#include <algorithm>
#include <cstdio>

#include <asio/write.hpp>

namespace wake::daemon {

const char* metrics_reject_name(MetricsReject r) noexcept {
    switch (r) {
        case MetricsReject::timeout:
            return "timeout";
        case MetricsReject::too_many:
            return "too_many";
        case MetricsReject::bad_request:
            return "bad_request";
        case MetricsReject::too_long:
            return "too_long";
        case MetricsReject::not_found:
            return "not_found";
        case MetricsReject::bad_method:
            return "bad_method";
        case MetricsReject::closed_early:
            return "closed_early";
    }
    return "?";
}

// One connection: read the head (bounded in bytes and in time), answer, close. Owned by the
// server's list while open; its pending handlers keep it alive after that and find it done.
class MetricsServer::Exchange : public std::enable_shared_from_this<Exchange> {
public:
    Exchange(MetricsServer& server, asio::ip::tcp::socket socket)
        : server_(&server), socket_(std::move(socket)), deadline_(socket_.get_executor()) {}

    void start() {
        deadline_.expires_after(server_->options_.request_timeout);
        deadline_.async_wait([self = shared_from_this()](const std::error_code& ec) {
            if (ec || self->done_) return;
            self->end(MetricsReject::timeout);
        });
        read();
    }

    /// The server is going away: close without reporting back.
    void detach() noexcept {
        done_ = true;
        server_ = nullptr;
        deadline_.cancel();
        std::error_code ignored;
        socket_.close(ignored);
    }

private:
    static constexpr std::size_t read_chunk_bytes = 1024;

    void read() {
        // One byte past the limit, so that a head of exactly the limit without its end shows
        // as too long rather than waiting for more.
        const std::size_t limit = server_->options_.max_head_bytes + 1;
        const std::size_t have = request_.size();
        const std::size_t room = std::min(read_chunk_bytes, limit - have);
        request_.resize(have + room);
        socket_.async_read_some(
            asio::buffer(request_.data() + have, room),
            [self = shared_from_this(), have](const std::error_code& ec, std::size_t n) {
                self->on_read(ec, have, n);
            });
    }

    void on_read(const std::error_code& ec, std::size_t had, std::size_t n) {
        if (done_) return;
        request_.resize(had + n);
        if (ec) {
            end(MetricsReject::closed_early);
            return;
        }
        const HttpRequestHead head =
            parse_http_request_head(request_, server_->options_.max_head_bytes);
        switch (head.status) {
            case HttpHeadStatus::incomplete:
                read();
                return;
            case HttpHeadStatus::too_long:
                reject(MetricsReject::too_long, "431 Request Header Fields Too Large");
                return;
            case HttpHeadStatus::bad_request_line:
            case HttpHeadStatus::bad_version:
            case HttpHeadStatus::bad_header:
                reject(MetricsReject::bad_request, "400 Bad Request");
                return;
            case HttpHeadStatus::complete:
                break;
        }
        if (head.method != "GET") {
            reject(MetricsReject::bad_method, "405 Method Not Allowed");
        } else if (head.path != "/metrics") {
            reject(MetricsReject::not_found, "404 Not Found", "see /metrics\n");
        } else {
            ++server_->stats_.scrapes;
            respond("200 OK", server_->render_());
        }
    }

    void reject(MetricsReject why, const char* status, std::string body = {}) {
        server_->count(why);
        respond(status, std::move(body));
    }

    void respond(const char* status, std::string body) {
        response_ = std::string{"HTTP/1.0 "} + status +
                    "\r\nContent-Type: text/plain; version=0.0.4\r\nContent-Length: " +
                    std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
        asio::async_write(socket_, asio::buffer(response_),
                          [self = shared_from_this()](const std::error_code&, std::size_t) {
                              if (self->done_) return;
                              std::error_code ignored;
                              self->socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
                              self->close();
                          });
    }

    void end(MetricsReject why) {
        if (server_ != nullptr) server_->count(why);
        close();
    }

    void close() {
        if (done_) return;
        done_ = true;
        deadline_.cancel();
        std::error_code ignored;
        socket_.close(ignored);
        MetricsServer* server = server_;
        server_ = nullptr;
        if (server != nullptr) server->finish(*this);  // may drop the list's reference to this
    }

    MetricsServer* server_;
    asio::ip::tcp::socket socket_;
    asio::steady_timer deadline_;
    std::string request_;
    std::string response_;
    bool done_ = false;
};

MetricsServer::MetricsServer(asio::any_io_executor executor, asio::ip::tcp::endpoint listen,
                             std::function<std::string()> render, MetricsServerOptions options,
                             stream::LogSink log)
    : render_(std::move(render)),
      options_(options),
      listener_(std::move(executor), std::move(listen),
                {.name = "metrics",
                 .accept_retry_delay = options_.accept_retry_delay,
                 .max_connections = options_.max_connections},
                {.on_accept = [this](asio::ip::tcp::socket socket) { admit(std::move(socket)); },
                 .open_connections = [this] { return exchanges_.size(); },
                 .on_refused = [this] { count(MetricsReject::too_many); }},
                std::move(log)) {}

MetricsServer::~MetricsServer() {
    stop();
}

std::error_code MetricsServer::start() {
    return listener_.start();
}

void MetricsServer::stop() noexcept {
    listener_.stop();
    for (const auto& e : exchanges_) e->detach();
    exchanges_.clear();
}

asio::ip::tcp::endpoint MetricsServer::local_endpoint() const {
    return listener_.local_endpoint();
}

MetricsServerStats MetricsServer::stats() const {
    MetricsServerStats s = stats_;
    s.accept_errors = listener_.accept_errors();
    s.connections_open = exchanges_.size();
    return s;
}

void MetricsServer::finish(Exchange& exchange) {
    std::erase_if(exchanges_,
                  [&](const std::shared_ptr<Exchange>& p) { return p.get() == &exchange; });
}

void MetricsServer::admit(asio::ip::tcp::socket socket) {
    auto exchange = std::make_shared<Exchange>(*this, std::move(socket));
    exchanges_.push_back(exchange);
    exchange->start();
}

void MetricsServer::add_metrics(metrics::Registry& registry) const {
    using metrics::Type;
    registry.family("wake_metrics_scrapes_total", Type::counter, "Requests for /metrics answered");
    registry.family("wake_metrics_connections", Type::gauge, "Metrics connections open");
    registry.family("wake_metrics_accept_errors_total", Type::counter,
                    "Failed accepts on the metrics port (EMFILE: descriptors exhausted)");
    registry.family("wake_metrics_rejects_total", Type::counter,
                    "Metrics connections ended without a scrape, per reason");
    registry.add_collector([this](metrics::Samples& m) {
        const MetricsServerStats ms = stats();
        m.add("wake_metrics_scrapes_total", static_cast<double>(ms.scrapes));
        m.add("wake_metrics_connections", static_cast<double>(ms.connections_open));
        m.add("wake_metrics_accept_errors_total", static_cast<double>(ms.accept_errors));
        for (std::size_t r = 0; r < metrics_reject_count; ++r) {
            m.add("wake_metrics_rejects_total", static_cast<double>(ms.rejects[r]),
                  std::string{"reason=\""} + metrics_reject_name(static_cast<MetricsReject>(r)) +
                      "\"");
        }
    });
}

}  // namespace wake::daemon
