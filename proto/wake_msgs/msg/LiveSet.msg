# One vessel's whole live set at one tick: DDS topic rt/wake/live_set (ROS 2 /wake/live_set),
# type wake_msgs::msg::dds_::LiveSet_, reliable and transient-local. Keyed by `key` in
# proto/wake/v1/wake.idl, which is the authority on every field.
string key
uint64 clock_id
uint64 tick
float64 time_s
float64 step_s
uint8 encoding
float32 resolution_m
uint8[] run_emitters
uint32[] run_counts
uint32[] run_ages
uint8[] particles
