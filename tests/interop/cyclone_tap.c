// wake-cyclone-tap: wake's topics read with Cyclone DDS, a vendor other than the daemon's, one
// JSON line a sample. What it prints (and wake-dds-dump prints the same way from Fast DDS) lets
// the interop test compare both readers' samples field by field: Cyclone decoding the bytes
// Fast DDS wrote is wire interoperability, not the same library twice.
//
//     wake-cyclone-tap --domain N [--partition P] [--samples N] [--seconds S]
//
// First line {"ready":...} once its readers exist, then one line a sample of rt/wake/fleet,
// rt/wake/births and rt/wake/live_set: topic, key, clock_id, tick and the content; particle
// bytes as their length and 64-bit FNV-1a hash. Stops after --samples samples (0: no limit) or
// --seconds (0: none), or on SIGINT/SIGTERM.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cyclone_common.h"
#include "wake.h"

static const char program[] = "wake-cyclone-tap";
// JSON text of a string: quotes, backslashes and control characters escaped (RFC 8259 §7),
// other bytes as they are.
static void put_string(const char* s) {
    putchar('"');
    for (const unsigned char* c = (const unsigned char*)s; c != NULL && *c != '\0'; ++c) {
        if (*c == '"' || *c == '\\') {
            putchar('\\');
            putchar(*c);
        } else if (*c < 0x20) {
            printf("\\u%04x", *c);
        } else {
            putchar(*c);
        }
    }
    putchar('"');
}

// Doubles with 17 significant digits (what round-trips a binary64); not finite: null, as JSON
// has no NaN. wake-dds-dump prints them alike.
static void put_double(const char* name, double v) {
    if (isfinite(v)) {
        printf(",\"%s\":%.17g", name, v);
    } else {
        printf(",\"%s\":null", name);
    }
}

static void put_uint(const char* name, uint64_t v) {
    printf(",\"%s\":%llu", name, (unsigned long long)v);
}

static void put_bool(const char* name, bool v) {
    printf(",\"%s\":%s", name, v ? "true" : "false");
}

static void put_octets(const char* name, const dds_sequence_octet* s) {
    printf(",\"%s\":[", name);
    for (uint32_t i = 0; i < s->_length; ++i) printf(i == 0 ? "%u" : ",%u", s->_buffer[i]);
    putchar(']');
}

static void put_ulongs(const char* name, const dds_sequence_unsigned_long* s) {
    printf(",\"%s\":[", name);
    for (uint32_t i = 0; i < s->_length; ++i) printf(i == 0 ? "%u" : ",%u", s->_buffer[i]);
    putchar(']');
}

// The particle bytes as length and FNV-1a 64 (offset basis 14695981039346656037, prime
// 1099511628211: Fowler, Noll, Vo, draft-eastlake-fnv §2), so that a line stays short.
static void put_particles(const dds_sequence_octet* s) {
    uint64_t h = 14695981039346656037ULL;
    for (uint32_t i = 0; i < s->_length; ++i) {
        h ^= s->_buffer[i];
        h *= 1099511628211ULL;
    }
    printf(",\"particles_bytes\":%u,\"particles_fnv1a\":\"%016llx\"", s->_length,
           (unsigned long long)h);
}

static void put_head(const char* topic, const char* key, uint64_t clock_id, uint64_t tick) {
    printf("{\"topic\":\"%s\",\"key\":", topic);
    put_string(key);
    put_uint("clock_id", clock_id);
    put_uint("tick", tick);
}

static void print_fleet(const wake_msgs_msg_dds__FleetState_* s) {
    put_head("rt/wake/fleet", s->key, s->clock_id, s->tick);
    printf(",\"shard\":");
    put_string(s->shard);
    put_double("time_s", s->time_s);
    put_double("step_s", s->step_s);
    put_double("origin_lat_deg", s->origin_lat_deg);
    put_double("origin_lon_deg", s->origin_lon_deg);
    put_uint("mmsi", s->mmsi);
    printf(",\"name\":");
    put_string(s->name);
    put_bool("has_position", s->has_position);
    put_double("lat_deg", s->lat_deg);
    put_double("lon_deg", s->lon_deg);
    put_double("east_m", s->east_m);
    put_double("north_m", s->north_m);
    put_bool("has_heading", s->has_heading);
    put_double("heading_deg", s->heading_deg);
    put_bool("has_speed", s->has_speed);
    put_double("speed_kn", s->speed_kn);
    put_double("length_m", s->length_m);
    put_double("beam_m", s->beam_m);
    put_double("age_s", s->age_s);
    put_bool("stale", s->stale);
    put_bool("emitting", s->emitting);
    put_bool("position_is_antenna", s->position_is_antenna);
    printf(",\"sources\":[");
    for (uint32_t i = 0; i < s->sources._length; ++i) {
        if (i != 0) putchar(',');
        put_string(s->sources._buffer[i]);
    }
    printf("]}\n");
}

// One line per vessel entry of a Births_ part, headed by the entry's key and the part's tick.
static void print_births(const wake_msgs_msg_dds__Births_* s) {
    for (uint32_t i = 0; i < s->vessels._length; ++i) {
        const wake_msgs_msg_dds__VesselBirths_* e = &s->vessels._buffer[i];
        put_head("rt/wake/births", e->key, s->clock_id, s->tick);
        printf(",\"shard\":");
        put_string(s->shard);
        put_double("time_s", s->time_s);
        put_double("step_s", s->step_s);
        put_double("origin_lat_deg", s->origin_lat_deg);
        put_double("origin_lon_deg", s->origin_lon_deg);
        put_uint("part", s->part);
        put_uint("parts", s->parts);
        put_bool("has_position", e->has_position);
        put_double("lat_deg", e->lat_deg);
        put_double("lon_deg", e->lon_deg);
        put_double("east_m", e->east_m);
        put_double("north_m", e->north_m);
        put_bool("has_heading", e->has_heading);
        put_double("heading_deg", e->heading_deg);
        put_bool("has_speed", e->has_speed);
        put_double("speed_kn", e->speed_kn);
        put_double("length_m", e->length_m);
        put_double("beam_m", e->beam_m);
        put_double("age_s", e->age_s);
        put_bool("stale", e->stale);
        put_bool("emitting", e->emitting);
        put_bool("position_is_antenna", e->position_is_antenna);
        put_bool("continues", e->continues);
        put_uint("encoding", e->encoding);
        put_double("resolution_m", (double)e->resolution_m);
        put_octets("run_emitters", &e->run_emitters);
        put_ulongs("run_counts", &e->run_counts);
        put_particles(&e->particles);
        printf("}\n");
    }
}

static void print_live_set(const wake_msgs_msg_dds__LiveSet_* s) {
    put_head("rt/wake/live_set", s->key, s->clock_id, s->tick);
    put_double("time_s", s->time_s);
    put_double("step_s", s->step_s);
    put_uint("encoding", s->encoding);
    put_double("resolution_m", (double)s->resolution_m);
    put_octets("run_emitters", &s->run_emitters);
    put_ulongs("run_counts", &s->run_counts);
    put_ulongs("run_ages", &s->run_ages);
    put_particles(&s->particles);
    printf("}\n");
}

// The QoS Fast DDS's writers offer (src/dds/participant.cpp): fleet and live sets reliable
// and transient-local (a late reader gets each vessel's last), births best-effort. A reader
// asks no more than that, else it would match nothing.
static dds_entity_t make_reader(dds_entity_t participant, dds_entity_t subscriber,
                                const dds_topic_descriptor_t* type, const char* topic_name,
                                bool reliable, int32_t depth) {
    const dds_entity_t topic = dds_create_topic(participant, type, topic_name, NULL, NULL);
    if (topic < 0) {
        fprintf(stderr, "%s: cannot make topic %s: %s\n", program, topic_name,
                dds_strretcode(topic));
        return topic;
    }
    dds_qos_t* q = dds_create_qos();
    if (reliable) {
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
        dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    } else {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    }
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
    const dds_entity_t r = dds_create_reader(subscriber, topic, q, NULL);
    dds_delete_qos(q);
    if (r < 0) {
        fprintf(stderr, "%s: cannot read %s: %s\n", program, topic_name, dds_strretcode(r));
    }
    return r;
}

enum { batch = 64 };

// Takes what `reader` holds and prints it; the number of samples printed.
static uint64_t drain(dds_entity_t reader, int kind, uint64_t limit) {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    uint64_t printed = 0;
    for (;;) {
        samples[0] = NULL;  // loaned from the reader
        const dds_return_t n = dds_take(reader, samples, infos, batch, batch);
        if (n <= 0) return printed;
        for (dds_return_t i = 0; i < n && (limit == 0 || printed < limit); ++i) {
            if (!infos[i].valid_data) continue;
            if (kind == 0) print_fleet(samples[i]);
            if (kind == 1) print_births(samples[i]);
            if (kind == 2) print_live_set(samples[i]);
            ++printed;
        }
        (void)dds_return_loan(reader, samples, n);
        fflush(stdout);
        if (limit != 0 && printed >= limit) return printed;
    }
}

int main(int argc, char** argv) {
    uint64_t domain = 0;
    const char* partition = "";
    uint64_t max_samples = 0;
    double seconds = 0.0;
    bool have_domain = false;
    for (int i = 1; i < argc; ++i) {
        bool ok = true;
        if (wake_cyclone_domain_option(program, argc, argv, &i, &domain, &have_domain, &partition,
                                       &ok)) {
            // --domain or --partition, taken
        } else if (strcmp(argv[i], "--samples") == 0) {
            ok = wake_cyclone_uint_arg(program, argc, argv, &i, &max_samples);
        } else if (strcmp(argv[i], "--seconds") == 0) {
            ok = wake_cyclone_double_arg(program, argc, argv, &i, &seconds);
        } else {
            fprintf(stderr, "%s: unknown option %s\n", program, argv[i]);
            ok = false;
        }
        if (!ok) return 2;
    }
    // RTPS 2.2 §9.6.1.1: domain ids above 232 have no ports.
    if (!have_domain || domain > 232) {
        fprintf(stderr, "usage: %s --domain 0..232 [--partition P] [--samples N] [--seconds S]\n",
                program);
        return 2;
    }
    wake_cyclone_catch_stop_signals();

    const dds_entity_t participant = wake_cyclone_participant((uint32_t)domain);
    if (participant < 0) return 1;
    const dds_entity_t subscriber = wake_cyclone_subscriber(participant, partition);
    const dds_entity_t readers[3] = {
        make_reader(participant, subscriber, &wake_msgs_msg_dds__FleetState__desc, "rt/wake/fleet",
                    true, 8),
        make_reader(participant, subscriber, &wake_msgs_msg_dds__Births__desc, "rt/wake/births",
                    false, 32),
        make_reader(participant, subscriber, &wake_msgs_msg_dds__LiveSet__desc, "rt/wake/live_set",
                    true, 4),
    };
    const dds_entity_t ws = dds_create_waitset(participant);
    for (int k = 0; k < 3; ++k) {
        if (subscriber < 0 || readers[k] < 0) {
            (void)dds_delete(participant);
            return 1;
        }
        (void)dds_set_status_mask(readers[k], DDS_DATA_AVAILABLE_STATUS);
        (void)dds_waitset_attach(ws, readers[k], readers[k]);
    }
    printf("{\"ready\":\"%s\",\"domain\":%llu,\"partition\":", program, (unsigned long long)domain);
    put_string(partition);
    printf("}\n");
    fflush(stdout);

    const dds_time_t deadline =
        seconds > 0.0 ? dds_time() + (dds_duration_t)(seconds * 1e9) : DDS_NEVER;
    uint64_t printed = 0;
    while (!wake_cyclone_stop_requested() && (max_samples == 0 || printed < max_samples)) {
        // A bounded wait, so that a signal is seen within it.
        dds_time_t until = dds_time() + DDS_MSECS(100);
        if (until > deadline) until = deadline;
        (void)dds_waitset_wait_until(ws, NULL, 0, until);
        for (int k = 0; k < 3; ++k) {
            const uint64_t left = max_samples == 0 ? 0 : max_samples - printed;
            printed += drain(readers[k], k, left);
            if (max_samples != 0 && printed >= max_samples) break;
        }
        if (dds_time() >= deadline) break;
    }
    (void)dds_delete(participant);
    return 0;
}
