// wake-cyclone-rogue: a Cyclone DDS writer of a struct that is not wake's ShipState_ under
// ShipState_'s type name on rt/wake/ship_state (rogue.idl), as a misconfigured simulator or a
// hostile host would publish it. DDS matches by names alone (Fast DDS 2.9 has no type
// consistency check for these types), so waked's dds:// source receives these bytes and must
// refuse them without falling over.
//
//     wake-cyclone-rogue --domain N [--partition P] [--word W] [--junk-bytes N]
//                        [--rate-hz R] [--count N]
//
// Read as ShipState_, `word`'s low four bytes are the key's length (default 0xfffffff0: a
// string longer than any sample) and, with --word 4, the byte after the four-byte key is the
// first boolean, `junk`'s length (not 0 or 1 unless asked). Prints {"ready":...} once its
// writer matched a reader, writes --count samples (0: until SIGINT/SIGTERM), then
// {"written":N}.
#include <stdio.h>
#include <string.h>

#include "cyclone_common.h"
#include "rogue.h"

static const char program[] = "wake-cyclone-rogue";
int main(int argc, char** argv) {
    uint64_t domain = 0;
    bool have_domain = false;
    const char* partition = "";
    uint64_t word = 0xfffffff0u;
    uint64_t junk_bytes = 16;
    double rate_hz = 20.0;
    uint64_t count = 0;
    for (int i = 1; i < argc; ++i) {
        bool ok = true;
        if (wake_cyclone_domain_option(program, argc, argv, &i, &domain, &have_domain, &partition,
                                       &ok)) {
            // --domain or --partition, taken
        } else if (strcmp(argv[i], "--word") == 0) {
            ok = wake_cyclone_uint_arg(program, argc, argv, &i, &word);
        } else if (strcmp(argv[i], "--junk-bytes") == 0) {
            ok = wake_cyclone_uint_arg(program, argc, argv, &i, &junk_bytes);
        } else if (strcmp(argv[i], "--rate-hz") == 0) {
            ok = wake_cyclone_double_arg(program, argc, argv, &i, &rate_hz);
        } else if (strcmp(argv[i], "--count") == 0) {
            ok = wake_cyclone_uint_arg(program, argc, argv, &i, &count);
        } else {
            fprintf(stderr, "%s: unknown option %s\n", program, argv[i]);
            ok = false;
        }
        if (!ok) return 2;
    }
    // RTPS 2.2 §9.6.1.1: domain ids above 232 have no ports.
    if (!have_domain || domain > 232 || !(rate_hz > 0.0) || junk_bytes > 4096) {
        fprintf(stderr,
                "usage: %s --domain 0..232 [--partition P] [--word W] [--junk-bytes 0..4096] "
                "[--rate-hz R] [--count N]\n",
                program);
        return 2;
    }
    wake_cyclone_catch_stop_signals();

    const dds_entity_t participant = wake_cyclone_participant((uint32_t)domain);
    if (participant < 0) return 1;
    const dds_entity_t writer =
        wake_cyclone_matched_writer(program, participant, (uint32_t)domain, partition,
                                    &wake_msgs_msg_dds__ShipState__desc, "rt/wake/ship_state");
    if (writer < 0) {
        (void)dds_delete(participant);
        return 1;
    }

    static uint8_t junk[4096];
    for (size_t i = 0; i < sizeof junk; ++i) junk[i] = (uint8_t)(0x5au + i * 131u);
    const dds_duration_t period = (dds_duration_t)(1e9 / rate_hz);
    uint64_t written = 0;
    while (!wake_cyclone_stop_requested() && (count == 0 || written < count)) {
        wake_msgs_msg_dds__ShipState_ s;
        memset(&s, 0, sizeof s);
        s.word = word;
        s.junk._length = s.junk._maximum = (uint32_t)junk_bytes;
        s.junk._buffer = junk;
        const dds_return_t rc = dds_write(writer, &s);
        if (rc != DDS_RETCODE_OK) {
            fprintf(stderr, "%s: write: %s\n", program, dds_strretcode(rc));
            break;
        }
        ++written;
        dds_sleepfor(period);  // a steady trickle, as a misconfigured publisher's
    }
    printf("{\"written\":%llu}\n", (unsigned long long)written);
    fflush(stdout);
    (void)dds_delete(participant);
    return 0;
}
