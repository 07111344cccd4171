<?xml version="1.0" encoding="UTF-8"?>
<!--
  waked's DDS QoS written out as Fast DDS XML profiles (docs/daemon.md, "Distribution"): what
  the code uses when no profile of these names is loaded. Copy this file, change what you
  need and name it in waked's configuration ([output."dds://…"] profiles = "PATH", or
  [source."dds://…"]) or in FASTRTPS_DEFAULT_PROFILES_FILE, as for any Fast DDS program.
  A profile present replaces the code's defaults for its channel whole; ownership, its
  strength and the liveliness lease that waked's configuration sets are applied over it.

  One default is the code's alone, as Fast DDS 2.9's XML has no flow controllers: live sets
  are written in asynchronous mode through a flow controller of 256 KiB per 10 ms, so that
  repairs to readers that cannot keep up cost waked that much at most. A wake.live_set.writer
  profile here replaces that too (its writes then go at once, at any rate).

  Channels: wake.fleet (rt/wake/fleet), wake.births (rt/wake/births), wake.live_set
  (rt/wake/live_set), wake.ship_state (rt/wake/ship_state); each .writer and .reader.
  The participant profile (wake.participant) is left out on purpose: without it a
  participant speaks on loopback only, or on the interfaces its dds:// URI names; with it,
  the profile's transports and discovery are used instead (and the URI's interface, peer and
  multicast keys are not).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="wake.fleet.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>250000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>83333333</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_writer profile_name="wake.births.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32768</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>250000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>83333333</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_writer profile_name="wake.live_set.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>250000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>83333333</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="wake.fleet.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="wake.births.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>65536</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="wake.live_set.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="wake.ship_state.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>800000</max_samples>
          <max_instances>100000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
