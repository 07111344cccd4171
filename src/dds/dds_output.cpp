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
    double fleet_period_s = 1.0;
    double resolution_m = 0.05;
    std::uint32_t births_part_bytes = 16000;
    std::string shard;
    std::string profiles_file;
};

// A tick's records, written at once from the tick (publish_fleet), or its births and live
// sets, written from the output's thread (publish_particles).
struct Batch {
    std::uint64_t tick = 0;
    double time_s = 0.0;
    double step_s = 0.0;
    double origin_lat_deg = 0.0;
    double origin_lon_deg = 0.0;
    bool has_fleet = false;                  // the tick had vessels to describe (an origin)
    std::vector<msgs::FleetState_> fleet;    // records of vessels that changed, at once
    std::vector<msgs::FleetState_> refresh;  // records due by fleet_period_s, in turn
    std::vector<std::string> gone;           // vessels the fleet no longer has
    struct VesselParts {
        msgs::VesselBirths_ entry;  // the pose and `continues`; runs from `births`
        std::string births;         // a BirthsFrame holding the vessel's entry (empty: none born)
        std::string live;           // the same for its whole live set, if one is due
    };
    std::vector<VesselParts> parts;
};

// What the tick thread wrote of a vessel's record last: a new record is due when any of it
// changed otherwise than by the tick's dead reckoning.
struct Record {
    std::uint64_t tick = 0;  // of the record written last
    std::uint64_t seen = 0;  // the last tick the fleet had the vessel
    double age_s = 0.0;
    std::uint32_t slot = 0;  // its tick in each fleet period
    std::uint32_t mmsi = 0;
    std::string name;
    std::vector<std::string> sources;
    bool has_position = false;
    bool has_heading = false;
    bool has_speed = false;
    double length_m = 0.0;
    double beam_m = 0.0;
    bool stale = false;
    bool emitting = false;
    bool position_is_antenna = false;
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
    void write_births(Batch& b);
    /// Whether `v`'s record is due this tick: it changed (an observation, its labels, size or
    /// flags), or it is its turn in the fleet period.
    enum class Due : std::uint8_t { no, changed, turn };
    [[nodiscard]] Due record_due(const stream::SnapshotVessel& v, std::uint64_t tick,
                                 double step_s);
    // The lease: a writer that wrote nothing for a while asserts its liveliness.
    void keep_alive(fdds::DataWriter* w, std::atomic<std::int64_t>& last, bool wrote);
    void count(Counter c, std::uint64_t n = 1) {
        counters_[c].fetch_add(n, std::memory_order_relaxed);
    }
    // One sample, counted as `written` or as a failure.
    void write(fdds::DataWriter* w, void* sample, Counter written) {
        count(w->write(sample) ? written : write_failures);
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
    std::uint32_t fleet_every_ = 1;
    // The tick thread's own: every vessel's last record, and the records due in turn, for
    // the writer thread with the tick's births.
    std::unordered_map<std::string, Record> records_;
    std::vector<msgs::FleetState_> refresh_;
    bool running_ = false;
    bool taking_ = false;  // this tick's births are wanted

    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<Batch> queue_;
    bool stopping_ = false;
    std::thread writer_;
    std::array<std::atomic<std::uint64_t>, counter_count> counters_{};
    // The writer thread's own.
    msgs::FleetState_ fleet_sample_;
    std::vector<msgs::Births_> births_samples_;  // a tick's parts
    msgs::LiveSet_ live_sample_;
    v1::BirthsFrame parse_;
    // When each writer last wrote or asserted its liveliness (steady clock, ns).
    std::atomic<std::int64_t> fleet_alive_{0}, births_alive_{0}, live_alive_{0};
};

// What changes from tick to tick, into a FleetState_ or a VesselBirths_ (the same members).
template <class Sample>
void set_pose(const stream::SnapshotVessel& v, Sample& s) {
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
}

stream::SnapshotContent nothing() {
    stream::SnapshotContent c;
    c.positions = false;
    return c;
}

// Ticks queued for the writer thread at most: beyond, the oldest births go.
constexpr std::size_t max_queued_batches = 16;
// Births_ samples a tick at most (the writer's and readers' history depth per shard), and
// what an entry holds beside its key and runs (its pose, flags and sequence lengths).
constexpr std::size_t max_births_parts = births_depth;
constexpr std::size_t entry_overhead_bytes = 112;

// About what an entry takes in its part, as CDR serializes it.
std::size_t entry_bytes(const msgs::VesselBirths_& e) {
    return entry_overhead_bytes + e.key().size() + e.run_emitters().size() +
           4 * e.run_counts().size() + e.particles().size();
}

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

DdsOutput::Due DdsOutput::record_due(const stream::SnapshotVessel& v, std::uint64_t tick,
                                     double step_s) {
    auto [it, fresh] = records_.try_emplace(v.key);
    Record& r = it->second;
    r.seen = tick;
    if (fresh) r.slot = static_cast<std::uint32_t>(std::hash<std::string>{}(v.key) % fleet_every_);
    // An observation since the last record: its age went back.
    const double aged = r.age_s + static_cast<double>(tick - r.tick) * step_s;
    const bool changed = fresh || v.age_s < aged - 0.5 * step_s || v.mmsi != r.mmsi ||
                         v.name != r.name || v.sources != r.sources ||
                         v.has_position != r.has_position || v.has_heading != r.has_heading ||
                         v.has_speed != r.has_speed || v.length_m != r.length_m ||
                         v.beam_m != r.beam_m || v.stale != r.stale || v.emitting != r.emitting ||
                         v.position_is_antenna != r.position_is_antenna;
    const bool turn = tick % fleet_every_ == r.slot % fleet_every_;
    if (!changed && !turn) return Due::no;
    r.tick = tick;
    r.age_s = v.age_s;
    r.mmsi = v.mmsi;
    r.name = v.name;
    r.sources = v.sources;
    r.has_position = v.has_position;
    r.has_heading = v.has_heading;
    r.has_speed = v.has_speed;
    r.length_m = v.length_m;
    r.beam_m = v.beam_m;
    r.stale = v.stale;
    r.emitting = v.emitting;
    r.position_is_antenna = v.position_is_antenna;
    return changed ? Due::changed : Due::turn;
}

stream::SnapshotContent DdsOutput::publish_fleet(const stream::Snapshot& snap) {
    if (!running_) return nothing();
    if (snap.step_s > 0.0) {
        live_every_ = static_cast<std::uint32_t>(
            std::max(1.0, std::round(options_.live_set_period_s / snap.step_s)));
        fleet_every_ = static_cast<std::uint32_t>(
            std::max(1.0, std::round(options_.fleet_period_s / snap.step_s)));
    }
    Batch b;
    b.tick = snap.tick;
    b.time_s = snap.time_s;
    b.step_s = snap.step_s;
    b.origin_lat_deg = snap.origin_lat_deg;
    b.origin_lon_deg = snap.origin_lon_deg;
    b.has_fleet = snap.has_fleet_parts;
    if (b.has_fleet) {
        for (const stream::SnapshotVessel& v : snap.vessels()) {
            const Due due = record_due(v, snap.tick, snap.step_s);
            if (due == Due::no) continue;
            msgs::FleetState_& s =
                due == Due::changed ? b.fleet.emplace_back() : b.refresh.emplace_back();
            s.key(v.key);
            s.shard(options_.shard);
            s.clock_id(clock_id_);
            s.tick(snap.tick);
            s.time_s(snap.time_s);
            s.step_s(snap.step_s);
            s.origin_lat_deg(snap.origin_lat_deg);
            s.origin_lon_deg(snap.origin_lon_deg);
            s.mmsi(v.mmsi);
            s.name(v.name);
            set_pose(v, s);
            s.sources(v.sources);
        }
        for (auto it = records_.begin(); it != records_.end();) {
            if (it->second.seen == snap.tick) {
                ++it;
                continue;
            }
            b.gone.push_back(it->first);
            it = records_.erase(it);
        }
    }
    // The records of the vessels that changed go at once, from the tick, before its births
    // are even made, as the TCP stream sends its FleetState (each write costs some tens of
    // microseconds: a tick of a thousand vessels heard once a second has a few dozen). Writes
    // never wait: keep-last histories, and sockets that drop what does not fit
    // (non_blocking_send) as a network would; a reliable reader has it repaired. The records
    // due in turn go from the writer thread, with the births.
    write_fleet(b);
    refresh_ = std::move(b.refresh);
    taking_ = snap.has_fleet_parts;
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
    b.tick = snap.tick;
    b.time_s = snap.time_s;
    b.step_s = snap.step_s;
    b.has_fleet = true;
    b.refresh = std::move(refresh_);
    refresh_.clear();
    b.origin_lat_deg = snap.origin_lat_deg;
    b.origin_lon_deg = snap.origin_lon_deg;
    b.parts.resize(snap.vessels().size());
    for (std::size_t i = 0; i < snap.vessels().size(); ++i) {
        const stream::SnapshotVessel& v = snap.vessels()[i];
        Batch::VesselParts& p = b.parts[i];
        msgs::VesselBirths_& e = p.entry;
        e.key(v.key);
        set_pose(v, e);
        e.continues(v.births_continue);
        if (v.births_continue && !v.births_parts.empty()) p.births = v.births_parts.front();
        if (v.has_live && !v.live_parts.empty()) p.live = v.live_parts.front();
    }
    push(std::move(b));
}

void DdsOutput::push(Batch&& batch) {
    {
        const std::lock_guard lock{mutex_};
        if (queue_.size() >= max_queued_batches) {
            // Behind: the oldest births go.
            count(ticks_dropped);
            queue_.pop_front();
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
        write_births(b);
    }
}

void DdsOutput::keep_alive(fdds::DataWriter* w, std::atomic<std::int64_t>& last, bool wrote) {
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count();
    if (wrote) {
        last = now;
        return;
    }
    // MANUAL_BY_TOPIC: every write asserts the lease; a writer with nothing to write asserts
    // it a few times a lease, so that a quiet fleet's writer is not taken for dead (and an
    // exclusive instance handed to the standby) between two records.
    if (static_cast<double>(now - last.load()) < options_.tuning.lease_s / 4.0 * 1e9) return;
    (void)w->assert_liveliness();
    last = now;
}

void DdsOutput::write_fleet(const Batch& b) {
    for (const msgs::FleetState_& s : b.fleet) {
        write(fleet_, const_cast<msgs::FleetState_*>(&s), fleet_written);
    }
    keep_alive(fleet_, fleet_alive_, !b.fleet.empty());
    if (!b.has_fleet) {
        // No world yet: nothing to say, but alive (the lease) all the same.
        keep_alive(births_, births_alive_, false);
        keep_alive(live_, live_alive_, false);
    }
    // Vessels the fleet no longer has: no writer of theirs left here (an exclusive instance
    // passes to the next strongest writer that has it; with none, readers drop it).
    for (const std::string& key : b.gone) {
        fleet_sample_.key(key);
        live_sample_.key(key);
        (void)fleet_->unregister_instance(&fleet_sample_, fdds::HANDLE_NIL);
        (void)live_->unregister_instance(&live_sample_, fdds::HANDLE_NIL);
        count(unregistered);
    }
}

void DdsOutput::write_births(Batch& b) {
    for (msgs::FleetState_& s : b.refresh) write(fleet_, &s, fleet_written);
    // Births are volatile: with no reader matched they would reach nobody, now or later, so
    // they are not written (the lease is asserted all the same). Live sets are, for readers
    // to come.
    fdds::PublicationMatchedStatus matched;
    const bool births_read =
        births_->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
        matched.current_count > 0;
    bool wrote_live = false;
    std::size_t bytes = 0;  // of the entries, about as CDR serializes them
    for (Batch::VesselParts& p : b.parts) {
        msgs::VesselBirths_& e = p.entry;
        e.encoding(0);
        e.resolution_m(static_cast<float>(options_.resolution_m));
        e.run_emitters().clear();
        e.run_counts().clear();
        e.particles().clear();
        if (births_read && !p.births.empty() && parse_.ParseFromString(p.births) &&
            parse_.vessels_size() == 1) {
            from_vessel_births(parse_.vessels(0), e);
        }
        bytes += entry_bytes(e);
        if (p.live.empty() || !parse_.ParseFromString(p.live) || parse_.vessels_size() != 1) {
            continue;
        }
        live_sample_.key(e.key());
        live_sample_.clock_id(clock_id_);
        live_sample_.tick(b.tick);
        live_sample_.time_s(b.time_s);
        live_sample_.step_s(b.step_s);
        from_vessel_births(parse_.vessels(0), live_sample_);
        write(live_, &live_sample_, live_sets_written);
        wrote_live = true;
    }
    keep_alive(live_, live_alive_, wrote_live);
    if (!births_read) {
        keep_alive(births_, births_alive_, false);
        return;
    }
    // The tick in parts of about births_part_bytes, max_births_parts at most, vessels in order.
    const std::size_t part_bytes =
        std::max<std::size_t>(options_.births_part_bytes, bytes / max_births_parts + 1);
    const std::size_t parts =
        std::max<std::size_t>(1, std::min(max_births_parts, (bytes + part_bytes - 1) / part_bytes));
    if (births_samples_.size() < parts) births_samples_.resize(parts);
    std::size_t part = 0;
    std::size_t filled = 0;
    for (std::size_t k = 0; k < parts; ++k) births_samples_[k].vessels().clear();
    for (Batch::VesselParts& p : b.parts) {
        const std::size_t n = entry_bytes(p.entry);
        if (filled > 0 && filled + n > part_bytes && part + 1 < parts) {
            ++part;
            filled = 0;
        }
        births_samples_[part].vessels().push_back(std::move(p.entry));
        filled += n;
    }
    const std::size_t used = part + 1;
    for (std::size_t k = 0; k < used; ++k) {
        msgs::Births_& s = births_samples_[k];
        s.shard(options_.shard);
        s.clock_id(clock_id_);
        s.tick(b.tick);
        s.time_s(b.time_s);
        s.step_s(b.step_s);
        s.origin_lat_deg(b.origin_lat_deg);
        s.origin_lon_deg(b.origin_lon_deg);
        s.part(static_cast<std::uint16_t>(k));
        s.parts(static_cast<std::uint16_t>(used));
        write(births_, &s, births_written);
    }
    keep_alive(births_, births_alive_, true);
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
                .number("fleet_period_s", o->fleet_period_s, 0.02, 3600.0)
                .count("births_part_bytes", o->births_part_bytes, 1000, 60000)
                .text("shard", o->shard)
                .number("resolution_m", o->resolution_m, 0.001, 1.0)
                .text("profiles", o->profiles_file);
            if (auto s = table->status(); !s) return s.error();
            if (o->shard.size() > max_text_bytes) {
                return common::SetupError{"shard: at most " + std::to_string(max_text_bytes) +
                                          " bytes"};
            }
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
