// wake-cyclone-pub: wake's input and output topics written with Cyclone DDS, for the interop
// tests. ShipState_ samples of one vessel to rt/wake/ship_state, as a host simulator on
// another vendor would write them (waked's dds:// source must track it); or, with --births,
// Births_ samples that are well-formed CDR but carry garbage particle bytes and absurd run
// counts, as a rogue publisher in waked's output domain would (a DdsFeed must refuse them).
//
//     wake-cyclone-pub --domain N [--partition P] [--key K] [--mmsi M] [--name S]
//                      [--lat D --lon D] [--heading D] [--speed KN] [--length M --beam M]
//                      [--births] [--rate-hz R] [--count N]
//
// Values are written as given: "nan", "inf" and out-of-range numbers included. Prints
// {"ready":...} once its writer matched a reader (none within 30 s: exit 1), writes --count
// samples (0: until SIGINT/SIGTERM) at --rate-hz, then {"written":N}.
#include <stdio.h>
#include <string.h>

#include "cyclone_common.h"
#include "wake.h"

static const char program[] = "wake-cyclone-pub";
struct options {
    uint64_t domain;
    const char* partition;
    const char* key;
    uint64_t mmsi;
    const char* name;
    double lat_deg, lon_deg, heading_deg, speed_kn, length_m, beam_m;
    bool has_position, has_heading, has_speed, has_size, births;
    double rate_hz;
    uint64_t count;
};

static bool parse(int argc, char** argv, struct options* o) {
    bool have_domain = false;
    bool have_lat = false;
    bool have_lon = false;
    bool have_length = false;
    bool have_beam = false;
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        bool ok = true;
        if (wake_cyclone_domain_option(program, argc, argv, &i, &o->domain, &have_domain,
                                       &o->partition, &ok)) {
            // --domain or --partition, taken
        } else if (strcmp(a, "--key") == 0) {
            ok = wake_cyclone_text_arg(program, argc, argv, &i, &o->key);
        } else if (strcmp(a, "--name") == 0) {
            ok = wake_cyclone_text_arg(program, argc, argv, &i, &o->name);
        } else if (strcmp(a, "--mmsi") == 0) {
            ok = wake_cyclone_uint_arg(program, argc, argv, &i, &o->mmsi);
        } else if (strcmp(a, "--lat") == 0) {
            ok = have_lat = wake_cyclone_double_arg(program, argc, argv, &i, &o->lat_deg);
        } else if (strcmp(a, "--lon") == 0) {
            ok = have_lon = wake_cyclone_double_arg(program, argc, argv, &i, &o->lon_deg);
        } else if (strcmp(a, "--heading") == 0) {
            ok = o->has_heading = wake_cyclone_double_arg(program, argc, argv, &i, &o->heading_deg);
        } else if (strcmp(a, "--speed") == 0) {
            ok = o->has_speed = wake_cyclone_double_arg(program, argc, argv, &i, &o->speed_kn);
        } else if (strcmp(a, "--length") == 0) {
            ok = have_length = wake_cyclone_double_arg(program, argc, argv, &i, &o->length_m);
        } else if (strcmp(a, "--beam") == 0) {
            ok = have_beam = wake_cyclone_double_arg(program, argc, argv, &i, &o->beam_m);
        } else if (strcmp(a, "--births") == 0) {
            o->births = true;
        } else if (strcmp(a, "--rate-hz") == 0) {
            ok = wake_cyclone_double_arg(program, argc, argv, &i, &o->rate_hz);
        } else if (strcmp(a, "--count") == 0) {
            ok = wake_cyclone_uint_arg(program, argc, argv, &i, &o->count);
        } else {
            fprintf(stderr, "%s: unknown option %s\n", program, a);
            ok = false;
        }
        if (!ok) return false;
    }
    o->has_position = have_lat && have_lon;
    o->has_size = have_length && have_beam;
    // RTPS 2.2 §9.6.1.1: domain ids above 232 have no ports.
    if (!have_domain || o->domain > 232 || !(o->rate_hz > 0.0) || have_lat != have_lon ||
        have_length != have_beam) {
        fprintf(stderr,
                "usage: %s --domain 0..232 [--partition P] [--key K] [--mmsi M] [--name S] "
                "[--lat D --lon D] [--heading D] [--speed KN] [--length M --beam M] [--births] "
                "[--rate-hz R] [--count N]\n",
                program);
        return false;
    }
    return true;
}

static void fill_ship_state(const struct options* o, wake_msgs_msg_dds__ShipState_* s) {
    memset(s, 0, sizeof *s);
    s->key = (char*)o->key;
    s->has_mmsi = o->mmsi != 0;
    s->mmsi = (uint32_t)o->mmsi;
    s->has_name = o->name[0] != '\0';
    s->name = (char*)o->name;
    s->has_position = o->has_position;
    s->lat_deg = o->lat_deg;
    s->lon_deg = o->lon_deg;
    s->has_heading = o->has_heading;
    s->heading_deg = o->heading_deg;
    s->has_speed = o->has_speed;
    s->speed_kn = o->speed_kn;
    s->has_size = o->has_size;
    s->length_m = o->length_m;
    s->beam_m = o->beam_m;
    s->unix_time_s = 0.0;
}

// A Births_ whose CDR is well-formed but whose content is not: one vessel entry with one run
// of 4e9 particles over 37 bytes that hold no whole particle of either encoding
// (docs/daemon.md, "Distribution").
static uint8_t rogue_emitters[1] = {0};
static uint32_t rogue_counts[1] = {4000000000u};
static uint8_t rogue_particles[37];
static wake_msgs_msg_dds__VesselBirths_ rogue_entry;

static void fill_rogue_births(const struct options* o, uint64_t tick,
                              wake_msgs_msg_dds__Births_* s) {
    memset(s, 0, sizeof *s);
    memset(&rogue_entry, 0, sizeof rogue_entry);
    for (size_t i = 0; i < sizeof rogue_particles; ++i) {
        rogue_particles[i] = (uint8_t)(0xA5u ^ (uint8_t)(i * 37u + tick));
    }
    s->shard = (char*)"rogue";
    s->clock_id = 0x726f677565ULL;  // "rogue"
    s->tick = tick;
    s->step_s = 1.0 / 60.0;
    s->time_s = (double)tick * s->step_s;
    s->part = 0;
    s->parts = 1;
    rogue_entry.key = (char*)o->key;
    rogue_entry.continues = true;
    rogue_entry.encoding = 0;
    rogue_entry.resolution_m = 0.05f;
    rogue_entry.run_emitters._length = rogue_entry.run_emitters._maximum = 1;
    rogue_entry.run_emitters._buffer = rogue_emitters;
    rogue_entry.run_counts._length = rogue_entry.run_counts._maximum = 1;
    rogue_entry.run_counts._buffer = rogue_counts;
    rogue_entry.particles._length = rogue_entry.particles._maximum =
        (uint32_t)sizeof rogue_particles;
    rogue_entry.particles._buffer = rogue_particles;
    s->vessels._length = s->vessels._maximum = 1;
    s->vessels._buffer = &rogue_entry;
}

int main(int argc, char** argv) {
    struct options o = {
        .partition = "", .key = "cyclone:1", .name = "", .rate_hz = 10.0, .count = 0};
    if (!parse(argc, argv, &o)) return 2;
    wake_cyclone_catch_stop_signals();

    const dds_entity_t participant = wake_cyclone_participant((uint32_t)o.domain);
    if (participant < 0) return 1;
    const dds_entity_t writer =
        o.births
            ? wake_cyclone_matched_writer(program, participant, (uint32_t)o.domain, o.partition,
                                          &wake_msgs_msg_dds__Births__desc, "rt/wake/births")
            : wake_cyclone_matched_writer(program, participant, (uint32_t)o.domain, o.partition,
                                          &wake_msgs_msg_dds__ShipState__desc,
                                          "rt/wake/ship_state");
    if (writer < 0) {
        (void)dds_delete(participant);
        return 1;
    }

    const dds_duration_t period = (dds_duration_t)(1e9 / o.rate_hz);
    uint64_t written = 0;
    while (!wake_cyclone_stop_requested() && (o.count == 0 || written < o.count)) {
        dds_return_t rc;
        if (o.births) {
            wake_msgs_msg_dds__Births_ b;
            fill_rogue_births(&o, written + 1, &b);
            rc = dds_write(writer, &b);
        } else {
            wake_msgs_msg_dds__ShipState_ s;
            fill_ship_state(&o, &s);
            rc = dds_write(writer, &s);
        }
        if (rc != DDS_RETCODE_OK) {
            fprintf(stderr, "%s: write: %s\n", program, dds_strretcode(rc));
            break;
        }
        ++written;
        dds_sleepfor(period);  // the publisher's rate, as a simulator's step
    }
    printf("{\"written\":%llu}\n", (unsigned long long)written);
    fflush(stdout);
    (void)dds_delete(participant);
    return 0;
}
