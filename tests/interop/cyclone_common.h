// What the Cyclone DDS test tools (wake-cyclone-tap, -pub, -rogue) share: joining a domain on
// loopback alone unless CYCLONEDDS_URI says otherwise, the partitioned publisher or
// subscriber, and reading numbers from the command line with a message on bad ones.
#ifndef WAKE_TESTS_INTEROP_CYCLONE_COMMON_H
#define WAKE_TESTS_INTEROP_CYCLONE_COMMON_H

#include <stdbool.h>
#include <stdint.h>

#include <dds/dds.h>

/// A participant of `domain`: the configuration CYCLONEDDS_URI names where it is set, else
/// loopback alone (waked's dds:// URIs without `interface`); negative (a DDS return code) and
/// a line on stderr if that fails.
dds_entity_t wake_cyclone_participant(uint32_t domain);

/// A subscriber or publisher of `partition` (DDS's default partition where empty).
dds_entity_t wake_cyclone_subscriber(dds_entity_t participant, const char* partition);
dds_entity_t wake_cyclone_publisher(dds_entity_t participant, const char* partition);

/// Reads argv[*i + 1] as a number into `out` (advancing *i); false, with a line on stderr
/// naming `program` and the option, if it is missing or not all a number.
bool wake_cyclone_double_arg(const char* program, int argc, char** argv, int* i, double* out);
bool wake_cyclone_uint_arg(const char* program, int argc, char** argv, int* i, uint64_t* out);
/// argv[*i + 1] as text, or false if missing.
bool wake_cyclone_text_arg(const char* program, int argc, char** argv, int* i, const char** out);

/// The options every tool has: --domain N (sets *have_domain) and --partition P. True if
/// argv[*i] was one of them (*ok false where its value was bad).
bool wake_cyclone_domain_option(const char* program, int argc, char** argv, int* i,
                                uint64_t* domain, bool* have_domain, const char** partition,
                                bool* ok);

/// SIGINT and SIGTERM ask the tool to stop (wake_cyclone_stop_requested), as the tests end it.
void wake_cyclone_catch_stop_signals(void);
bool wake_cyclone_stop_requested(void);

/// A writer of `type` on `topic_name` in `partition` that has matched a reader (within 30 s),
/// and the readiness line {"ready":program,"domain":N} printed; negative, with a line on
/// stderr, if it could not be made or matched nothing.
dds_entity_t wake_cyclone_matched_writer(const char* program, dds_entity_t participant,
                                         uint32_t domain, const char* partition,
                                         const dds_topic_descriptor_t* type,
                                         const char* topic_name);

#endif
