// The Cyclone DDS test tools' shared part; see cyclone_common.h.
#include "cyclone_common.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// Loopback alone, unicast discovery to 127.0.0.1: what waked's participants do without
// `interface` (src/dds/participant.cpp), so that nothing leaves the machine. Cyclone DDS 0.10's
// configuration elements (its ddsi_cfgelems.h): General/Interfaces/NetworkInterface@address,
// General/AllowMulticast, Discovery/Peers/Peer@address, Discovery/ParticipantIndex. "auto"
// takes a participant index and so a well-known unicast port (RTPS 2.2 §9.6.1.1: 7410 +
// 250 × domain + 2 × index), which Fast DDS's initial peer 127.0.0.1 probes for indices 0..4.
// MaxAutoParticipantIndex above Cyclone's default of 9: a test runs several tools a domain.
static const char loopback_config[] =
    "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
    "</Discovery>";

dds_entity_t wake_cyclone_participant(uint32_t domain) {
    const char* uri = getenv("CYCLONEDDS_URI");
    if (uri == NULL || uri[0] == '\0') {
        const dds_entity_t d = dds_create_domain(domain, loopback_config);
        if (d < 0) {
            fprintf(stderr, "cannot make DDS domain %u: %s\n", domain, dds_strretcode(d));
            return d;
        }
    }
    const dds_entity_t p = dds_create_participant(domain, NULL, NULL);
    if (p < 0) fprintf(stderr, "cannot join DDS domain %u: %s\n", domain, dds_strretcode(p));
    return p;
}

static dds_qos_t* partition_qos(const char* partition) {
    dds_qos_t* q = dds_create_qos();
    if (partition != NULL && partition[0] != '\0') dds_qset_partition1(q, partition);
    return q;
}

dds_entity_t wake_cyclone_subscriber(dds_entity_t participant, const char* partition) {
    dds_qos_t* q = partition_qos(partition);
    const dds_entity_t s = dds_create_subscriber(participant, q, NULL);
    dds_delete_qos(q);
    return s;
}

dds_entity_t wake_cyclone_publisher(dds_entity_t participant, const char* partition) {
    dds_qos_t* q = partition_qos(partition);
    const dds_entity_t p = dds_create_publisher(participant, q, NULL);
    dds_delete_qos(q);
    return p;
}

static volatile sig_atomic_t stop_signal = 0;

static void on_stop_signal(int signo) {
    (void)signo;
    stop_signal = 1;
}

void wake_cyclone_catch_stop_signals(void) {
    signal(SIGINT, on_stop_signal);
    signal(SIGTERM, on_stop_signal);
}

bool wake_cyclone_stop_requested(void) {
    return stop_signal != 0;
}

bool wake_cyclone_text_arg(const char* program, int argc, char** argv, int* i, const char** out) {
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: %s needs a value\n", program, argv[*i]);
        return false;
    }
    *i += 1;
    *out = argv[*i];
    return true;
}

bool wake_cyclone_double_arg(const char* program, int argc, char** argv, int* i, double* out) {
    const char* text = NULL;
    if (!wake_cyclone_text_arg(program, argc, argv, i, &text)) return false;
    char* end = NULL;
    errno = 0;
    *out = strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0') {
        fprintf(stderr, "%s: %s: '%s' is not a number\n", program, argv[*i - 1], text);
        return false;
    }
    return true;
}

bool wake_cyclone_uint_arg(const char* program, int argc, char** argv, int* i, uint64_t* out) {
    const char* text = NULL;
    if (!wake_cyclone_text_arg(program, argc, argv, i, &text)) return false;
    char* end = NULL;
    errno = 0;
    *out = strtoull(text, &end, 0);
    if (errno != 0 || end == text || *end != '\0' || text[0] == '-') {
        fprintf(stderr, "%s: %s: '%s' is not a whole number\n", program, argv[*i - 1], text);
        return false;
    }
    return true;
}

static bool wake_cyclone_wait_matched(dds_entity_t writer, dds_duration_t timeout) {
    const dds_entity_t participant = dds_get_participant(writer);
    const dds_entity_t ws = dds_create_waitset(participant);
    (void)dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS);
    (void)dds_waitset_attach(ws, writer, writer);
    const dds_time_t deadline = dds_time() + timeout;
    bool matched = false;
    while (!matched) {
        dds_publication_matched_status_t st;
        matched = dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK &&
                  st.current_count > 0;
        if (matched || dds_waitset_wait_until(ws, NULL, 0, deadline) <= 0) break;
    }
    if (!matched) {
        dds_publication_matched_status_t st;
        matched = dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK &&
                  st.current_count > 0;
    }
    (void)dds_delete(ws);
    return matched;
}

bool wake_cyclone_domain_option(const char* program, int argc, char** argv, int* i,
                                uint64_t* domain, bool* have_domain, const char** partition,
                                bool* ok) {
    if (strcmp(argv[*i], "--domain") == 0) {
        *ok = *have_domain = wake_cyclone_uint_arg(program, argc, argv, i, domain);
        return true;
    }
    if (strcmp(argv[*i], "--partition") == 0) {
        *ok = wake_cyclone_text_arg(program, argc, argv, i, partition);
        return true;
    }
    return false;
}

dds_entity_t wake_cyclone_matched_writer(const char* program, dds_entity_t participant,
                                         uint32_t domain, const char* partition,
                                         const dds_topic_descriptor_t* type,
                                         const char* topic_name) {
    const dds_entity_t publisher = wake_cyclone_publisher(participant, partition);
    const dds_entity_t topic = dds_create_topic(participant, type, topic_name, NULL, NULL);
    // Reliable (Cyclone's default) matches a best-effort reader as well as a reliable one.
    // wake's own topics are read with a MANUAL_BY_TOPIC liveliness lease of 0.25 s (what waked's
    // writers offer, src/dds/participant.cpp): a writer of them offers as much, asserted by
    // each write, or no reader of waked's matches it.
    dds_qos_t* q = dds_create_qos();
    if (strcmp(topic_name, "rt/wake/ship_state") != 0) {
        dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_TOPIC, DDS_MSECS(200));
    }
    const dds_entity_t writer =
        publisher < 0 || topic < 0 ? -1 : dds_create_writer(publisher, topic, q, NULL);
    dds_delete_qos(q);
    if (writer < 0) {
        fprintf(stderr, "%s: cannot make the writer of %s: %s\n", program, topic_name,
                dds_strretcode(writer));
        return writer;
    }
    if (!wake_cyclone_wait_matched(writer, DDS_SECS(30))) {
        fprintf(stderr, "%s: no reader of %s matched within 30 s\n", program, topic_name);
        return DDS_RETCODE_TIMEOUT;
    }
    printf("{\"ready\":\"%s\",\"domain\":%u}\n", program, domain);
    fflush(stdout);
    return writer;
}
