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

/// Waits until `writer` has matched at least one reader, up to `timeout`; false if none did.
bool wake_cyclone_wait_matched(dds_entity_t writer, dds_duration_t timeout);

#endif
