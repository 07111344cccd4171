# The DDS client library's pure parts and its QoS, label `unit` (dds:// URIs, samples ↔
# messages, the ROS 2 interface files against the IDL, participants' QoS and XML profiles).
wake_unit_test(dds_unit_test
    SOURCES dds_uri_test.cpp samples_test.cpp interface_files_test.cpp participant_test.cpp
    LIBS wake::dds_client)
wake_unit_test(dds_profiles_test SOURCES shipped_profiles_test.cpp LIBS wake::dds_client)
