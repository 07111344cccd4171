// The dds:// output; see dds_output.hpp.
#include "dds/dds_output.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <random>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "config/toml_reader.hpp"
#include "dds/dds_uri.hpp"
#include "dds/participant.hpp"
#include "dds/samples.hpp"
#include "metrics/registry.hpp"
#include "stream/encoder.hpp"
#include "wake/v1/stream.pb.h"
#include "wake/v1/wake.h"

namespace wake::dds {

namespace {

struct DdsOutputOptions final : stream::OutputOptions {
    WriterTuning tuning;
    double live_set_period_s = 4.0;
    double resolution_m = 0.05;
    std::string profiles_file;
};

// What the writer thread writes for one tick's first or second half.
struct Batch {
    bool births = false;  // else fleet
    std::uint64_t tick = 0;
    double time_s = 0.0;
    double step_s = 0.0;
    double origin_lat_deg = 0.0;
    double origin_lon_deg = 0.0;
    bool has_fleet = false;  // the tick had vessels to describe (an origin)
    std::vector<msgs::FleetState_> fleet;
    struct VesselParts {
        std::string key;
        bool continues = false;
        std::string births;  // a BirthsFrame holding the vessel's entry (empty: none born)
        std::string live;    // the same for its whole live set, if one is due
    };
    std::vector<VesselParts> parts;
};

enum Counter : std::size_t {
    fleet_written,
    births_written,
    live_sets_written,
    write_failures,
    ticks_dropped,
    unregistered,
    counter_count
};

class DdsOutput final : public stream::Output {
public:
    DdsOutput(std::string uri, const DdsOutputOptions& options, stream::OutputContext context)
        : uri_(std::move(uri)), options_(options), log_(std::move(context.log)) {}
    ~DdsOutput() override { stop(); }

    [[nodiscard]] common::SetupResult<> start() override;
    void stop() noexcept override;
    [[nodiscard]] std::string bound_uri() const override { return uri_; }
    [[nodiscard]] bool active() const noexcept override { return running_; }
    [[nodiscard]] stream::SnapshotContent publish_fleet(const stream::Snapshot& snap) override;
    void publish_particles(const stream::Snapshot& snap) override;
    void add_metrics(metrics::Registry& registry) const override;

private:
    void push(Batch&& batch);
    void run();
    void write_fleet(const Batch& b);
    void write_births(const Batch& b);
    void count(Counter c, std::uint64_t n = 1) {
        counters_[c].fetch_add(n, std::memory_order_relaxed);
    }

    std::string uri_;
    DdsOutputOptions options_;
    net::LogSink log_;
    std::unique_ptr<Participant> participant_;
    fdds::DataWriter* fleet_ = nullptr;
    fdds::DataWriter* births_ = nullptr;
    fdds::DataWriter* live_ = nullptr;
    std::uint64_t clock_id_ = 0;
    std::uint32_t live_every_ = 0;
    bool running_ = false;
    bool taking_ = false;  // this tick's births are wanted

    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<Batch> queue_;
    bool stopping_ = false;
    std::thread writer_;
    std::array<std::atomic<std::uint64_t>, counter_count> counters_{};
    // The writer thread's own: the keys it wrote last tick, to unregister those gone.
    std::unordered_set<std::string> written_;
    std::unordered_set<std::string> seen_;
    msgs::FleetState_ fleet_sample_;
    msgs::Births_ births_sample_;
    msgs::LiveSet_ live_sample_;
    v1::BirthsFrame parse_;
};

stream::SnapshotContent nothing() {
    stream::SnapshotContent c;
    c.positions = false;
    return c;
}

// Ticks queued for the writer thread at most: beyond, the oldest births go.
constexpr std::size_t max_queued_batches = 16;

common::SetupResult<> DdsOutput::start() {
    auto uri = parse_dds_uri(uri_);
    if (!uri) return uri.error();
    auto p = Participant::open(*uri, "waked", options_.profiles_file);
    if (!p) return p.error();
    participant_ = std::move(*p);
    Participant& part = *participant_;
    auto make = [&](Channel c) {
        return part.publisher().create_datawriter(&part.topic(c),
                                                  part.writer_qos(c, options_.tuning));
    };
    fleet_ = make(Channel::fleet);
    births_ = make(Channel::births);
    live_ = make(Channel::live_set);
    if (fleet_ == nullptr || births_ == nullptr || live_ == nullptr) {
        participant_.reset();
        return common::SetupError{"cannot make the DDS writers of " + uri_ +
                                  " (Fast DDS logs why on stderr)"};
    }
    // A clock of this run's own: its ticks count from this start.
    std::random_device rd;
    clock_id_ =
        (static_cast<std::uint64_t>(rd()) << 32U) ^ rd() ^
        static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
    running_ = true;
    writer_ = std::thread{[this] { run(); }};
    if (log_) {
        char clock[17];
        std::snprintf(clock, sizeof clock, "%016llx", static_cast<unsigned long long>(clock_id_));
        log_(net::LogLevel::info,
             "dds: " + uri_ + ": publishing, clock " + clock +
                 (options_.tuning.exclusive ? ", exclusive ownership, strength " +
                                                  std::to_string(options_.tuning.strength)
                                            : std::string{", shared ownership"}));
    }
    return {};
}

void DdsOutput::stop() noexcept {
    if (!running_) return;
    running_ = false;
    {
        const std::lock_guard lock{mutex_};
        stopping_ = true;
    }
    cv_.notify_all();
    if (writer_.joinable()) writer_.join();
    participant_.reset();
}

stream::SnapshotContent DdsOutput::publish_fleet(const stream::Snapshot& snap) {
    if (!running_) return nothing();
    Batch b;
    b.tick = snap.tick;
    b.time_s = snap.time_s;
    b.step_s = snap.step_s;
    b.origin_lat_deg = snap.origin_lat_deg;
    b.origin_lon_deg = snap.origin_lon_deg;
    b.has_fleet = snap.has_fleet_parts;
    if (b.has_fleet) {
        b.fleet.resize(snap.vessels().size());
        for (std::size_t i = 0; i < snap.vessels().size(); ++i) {
            const stream::SnapshotVessel& v = snap.vessels()[i];
            msgs::FleetState_& s = b.fleet[i];
            s.key(v.key);
            s.clock_id(clock_id_);
            s.tick(snap.tick);
            s.time_s(snap.time_s);
            s.step_s(snap.step_s);
            s.origin_lat_deg(snap.origin_lat_deg);
            s.origin_lon_deg(snap.origin_lon_deg);
            s.mmsi(v.mmsi);
            s.name(v.name);
            s.has_position(v.has_position);
            s.lat_deg(v.lat_deg);
            s.lon_deg(v.lon_deg);
            s.east_m(v.east_m);
            s.north_m(v.north_m);
            s.has_heading(v.has_heading);
            s.heading_deg(v.heading_deg);
            s.has_speed(v.has_speed);
            s.speed_kn(v.speed_kn);
            s.length_m(v.length_m);
            s.beam_m(v.beam_m);
            s.age_s(v.age_s);
            s.stale(v.stale);
            s.emitting(v.emitting);
            s.position_is_antenna(v.position_is_antenna);
            s.sources(v.sources);
        }
    }
    push(std::move(b));
    taking_ = snap.has_fleet_parts;
    if (snap.step_s > 0.0) {
        live_every_ = static_cast<std::uint32_t>(
            std::max(1.0, std::round(options_.live_set_period_s / snap.step_s)));
    }
    if (!taking_) return nothing();
    return {.positions = false,
            .births = true,
            .live_sets = false,
            .births_encodings = {stream::births_encoding(
                {stream::Encoding::int16, static_cast<float>(options_.resolution_m)})},
            .live_set_every = live_every_,
            .live_parts = true};
}

void DdsOutput::publish_particles(const stream::Snapshot& snap) {
    if (!running_ || !taking_) return;
    Batch b;
    b.births = true;
    b.tick = snap.tick;
    b.time_s = snap.time_s;
    b.step_s = snap.step_s;
    b.has_fleet = true;
    b.parts.resize(snap.vessels().size());
    for (std::size_t i = 0; i < snap.vessels().size(); ++i) {
        const stream::SnapshotVessel& v = snap.vessels()[i];
        Batch::VesselParts& p = b.parts[i];
        p.key = v.key;
        p.continues = v.births_continue;
        if (v.births_continue && !v.births_parts.empty()) p.births = v.births_parts.front();
        if (v.has_live && !v.live_parts.empty()) p.live = v.live_parts.front();
    }
    push(std::move(b));
}

void DdsOutput::push(Batch&& batch) {
    {
        const std::lock_guard lock{mutex_};
        if (queue_.size() >= max_queued_batches) {
            // Behind: the oldest births go first, then the oldest FleetStates (a newer one of
            // every vessel is queued behind them).
            auto it =
                std::find_if(queue_.begin(), queue_.end(), [](const Batch& b) { return b.births; });
            if (it == queue_.end()) it = queue_.begin();
            if (it->births) count(ticks_dropped);
            queue_.erase(it);
        }
        queue_.push_back(std::move(batch));
    }
    cv_.notify_one();
}

void DdsOutput::run() {
    for (;;) {
        Batch b;
        {
            std::unique_lock lock{mutex_};
            cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
            if (queue_.empty()) return;
            b = std::move(queue_.front());
            queue_.pop_front();
        }
        if (b.births) {
            write_births(b);
        } else {
            write_fleet(b);
        }
    }
}

void DdsOutput::write_fleet(const Batch& b) {
    seen_.clear();
    for (const msgs::FleetState_& s : b.fleet) {
        if (fleet_->write(const_cast<msgs::FleetState_*>(&s))) {
            count(fleet_written);
        } else {
            count(write_failures);
        }
        seen_.insert(s.key());
    }
    if (!b.has_fleet) {
        // No world yet: nothing to say, but alive (the lease) all the same.
        (void)fleet_->assert_liveliness();
        (void)births_->assert_liveliness();
        (void)live_->assert_liveliness();
    }
    // Vessels the fleet no longer has: no writer of theirs left here (an exclusive instance
    // passes to the next strongest writer that has it; with none, readers drop it).
    for (auto it = written_.begin(); it != written_.end();) {
        if (seen_.contains(*it)) {
            ++it;
            continue;
        }
        fleet_sample_.key(*it);
        births_sample_.key(*it);
        live_sample_.key(*it);
        (void)fleet_->unregister_instance(&fleet_sample_, fdds::HANDLE_NIL);
        (void)births_->unregister_instance(&births_sample_, fdds::HANDLE_NIL);
        (void)live_->unregister_instance(&live_sample_, fdds::HANDLE_NIL);
        count(unregistered);
        it = written_.erase(it);
    }
    written_.insert(seen_.begin(), seen_.end());
}

void DdsOutput::write_births(const Batch& b) {
    // Births are volatile: with no reader matched they would reach nobody, now or later, so
    // they are not written (the lease is asserted all the same). Live sets are, for readers
    // to come.
    fdds::PublicationMatchedStatus matched;
    const bool births_read =
        births_->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
        matched.current_count > 0;
    if (!births_read) (void)births_->assert_liveliness();
    for (const Batch::VesselParts& p : b.parts) {
        if (births_read) {
            births_sample_.key(p.key);
            births_sample_.clock_id(clock_id_);
            births_sample_.tick(b.tick);
            births_sample_.time_s(b.time_s);
            births_sample_.step_s(b.step_s);
            births_sample_.continues(p.continues);
            births_sample_.run_emitters().clear();
            births_sample_.run_counts().clear();
            births_sample_.particles().clear();
            births_sample_.encoding(0);
            births_sample_.resolution_m(static_cast<float>(options_.resolution_m));
            if (!p.births.empty() && parse_.ParseFromString(p.births) &&
                parse_.vessels_size() == 1) {
                from_vessel_births(parse_.vessels(0), births_sample_);
            }
            if (births_->write(&births_sample_)) {
                count(births_written);
            } else {
                count(write_failures);
            }
        }
        if (p.live.empty() || !parse_.ParseFromString(p.live) || parse_.vessels_size() != 1) {
            continue;
        }
        live_sample_.key(p.key);
        live_sample_.clock_id(clock_id_);
        live_sample_.tick(b.tick);
        live_sample_.time_s(b.time_s);
        live_sample_.step_s(b.step_s);
        from_vessel_births(parse_.vessels(0), live_sample_);
        if (live_->write(&live_sample_)) {
            count(live_sets_written);
        } else {
            count(write_failures);
        }
    }
}

void DdsOutput::add_metrics(metrics::Registry& registry) const {
    using metrics::Type;
    registry.family("wake_dds_samples_written_total", Type::counter,
                    "DDS samples written, per output and topic");
    registry.family("wake_dds_write_failures_total", Type::counter,
                    "DDS writes that failed, per output");
    registry.family("wake_dds_ticks_dropped_total", Type::counter,
                    "Ticks whose births the DDS writer thread was too far behind to write");
    registry.family("wake_dds_instances_unregistered_total", Type::counter,
                    "Vessels a DDS output stopped publishing (gone from the fleet)");
    registry.family("wake_dds_matched_readers", Type::gauge,
                    "DDS readers matched now, per output and topic");
    registry.add_collector([this](metrics::Samples& m) {
        const std::string out = "output=\"" + metrics::escape(uri_) + "\"";
        auto get = [&](Counter c) {
            return static_cast<double>(counters_[c].load(std::memory_order_relaxed));
        };
        m.add("wake_dds_samples_written_total", get(fleet_written),
              out + ",topic=\"rt/wake/fleet\"");
        m.add("wake_dds_samples_written_total", get(births_written),
              out + ",topic=\"rt/wake/births\"");
        m.add("wake_dds_samples_written_total", get(live_sets_written),
              out + ",topic=\"rt/wake/live_set\"");
        m.add("wake_dds_write_failures_total", get(write_failures), out);
        m.add("wake_dds_ticks_dropped_total", get(ticks_dropped), out);
        m.add("wake_dds_instances_unregistered_total", get(unregistered), out);
        const std::pair<fdds::DataWriter*, const char*> writers[] = {
            {fleet_, "rt/wake/fleet"}, {births_, "rt/wake/births"}, {live_, "rt/wake/live_set"}};
        for (const auto& [w, topic] : writers) {
            fdds::PublicationMatchedStatus s;
            if (w == nullptr || w->get_publication_matched_status(s) != ReturnCode_t::RETCODE_OK) {
                continue;
            }
            m.add("wake_dds_matched_readers", s.current_count,
                  out + ",topic=\"" + std::string{topic} + "\"");
        }
    });
}

class DdsOutputKind final : public stream::OutputKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "dds"; }
    [[nodiscard]] std::string_view form() const noexcept override { return dds_uri_form; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return check_dds_uri(uri);
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const stream::OutputOptions>> read_options(
        config::TableReader* table) const override {
        auto o = std::make_shared<DdsOutputOptions>();
        if (table != nullptr) {
            if (table->has("ownership_strength")) {
                o->tuning.exclusive = true;
                table->count("ownership_strength", o->tuning.strength, 0, 2147483647U);
            }
            table->number("liveliness_lease_s", o->tuning.lease_s, 0.02, 60.0)
                .number("births_deadline_s", o->tuning.births_deadline_s, 0.02, 60.0)
                .number("live_set_period_s", o->live_set_period_s, 0.1, 3600.0)
                .number("resolution_m", o->resolution_m, 0.001, 1.0)
                .text("profiles", o->profiles_file);
            if (auto s = table->status(); !s) return s.error();
        }
        return std::shared_ptr<const stream::OutputOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<stream::Output> make(
        const std::string& uri, const stream::OutputOptions& options,
        stream::OutputContext context) const override {
        return std::make_unique<DdsOutput>(uri, dynamic_cast<const DdsOutputOptions&>(options),
                                           std::move(context));
    }
};

}  // namespace

const stream::OutputKind& dds_output_kind() {
    static const DdsOutputKind kind;
    return kind;
}

}  // namespace wake::dds
