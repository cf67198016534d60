<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of every sunfleet process (Fast DDS 2.9 XML profiles). Code never sets QoS itself: it names
  a participant profile and, per topic, a data_writer / data_reader profile from this file.

  Sizes: 4194304 B = 4 MiB, 8388608 B = 8 MiB. Durations in seconds / nanoseconds.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!--
      Every process boundary in sunfleet is a topic; participants sharing a process must take the
      same transport path as separate processes, so that in-process tests prove the transports.
    -->
    <library_settings>
      <intraprocess_delivery>OFF</intraprocess_delivery>
    </library_settings>

    <transport_descriptors>
      <!--
        A 640x480 rgb8 camera frame is 921600 B, i.e. 15 UDP fragments sent back to back; with the
        kernel's default 208 KiB socket buffers best-effort frames lose fragments and are dropped
        (3 frames of 20 arrived in test_dds without the 4 MiB buffers).
        maxInitialPeersRange: the initial peer 127.0.0.1 expands to the discovery ports of the
        participant ids 0..119 of the domain, whose ports still fit in 16 bits up to domain 231
        (dds_io::max_domain), so up to 120 participants per host find each other without
        multicast: a mission of 100 drones with the station's participants, a GUI and a
        recorder. A participant beyond the range still reaches those within it, but two beyond
        it never discover each other: with 60, the 100-drone mission's station started after its
        drones saw none of the last 40 (bench_fleet_scale), and with Fast DDS's default of 4,
        participants from the fifth on never discover each other.
      -->
      <transport_descriptor>
        <transport_id>sunfleet_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <!--
        A segment that holds a few whole camera frames, which then travel unfragmented; with the
        default 512 KiB segment not one frame of 20 arrived.
      -->
      <transport_descriptor>
        <transport_id>sunfleet_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
      </transport_descriptor>
      <!-- LAN: all interfaces (2.9 whitelists IP addresses, not interface names). -->
      <transport_descriptor>
        <transport_id>sunfleet_udp_lan</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <!--
      Default: localhost only. No packet may leave 127.0.0.0/8: builtin transports off (they would
      open every interface), discovery by unicast to the initial peer 127.0.0.1 instead of the
      default multicast group 239.255.0.1 (an explicit metatraffic unicast list with no multicast
      list keeps Fast DDS from adding its default multicast locators), user data over shared
      memory and UDP on 127.0.0.1 (Fast DDS 2.9 sends each sample to a peer of the same host over
      both; the reader drops the second copy).
      Participant lease 4 s (announced every 1 s): a vanished process is cleaned up in seconds,
      not the default 20 s.
    -->
    <participant profile_name="sunfleet_localhost" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_shm</transport_id>
          <transport_id>sunfleet_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- Like sunfleet_localhost without shared memory: proves large frames over UDP. -->
    <participant profile_name="sunfleet_udp_only">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!--
      Shared memory only, discovery included: no socket at all, one host. Proves that large frames
      travel over shared memory alone.
    -->
    <participant profile_name="sunfleet_shm_only">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_shm</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!--
      Real fleets across hosts: standard multicast discovery on every interface, shared memory
      between processes of one host. To pin one interface, copy this file, add its IPv4 address
      as an interfaceWhiteList entry of sunfleet_udp_lan and point SUNFLEET_QOS_FILE at the copy.
    -->
    <participant profile_name="sunfleet_lan">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_shm</transport_id>
          <transport_id>sunfleet_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!--
      sunfleet_localhost with DDS-Security (what the programs option "secure DIR" selects): the builtin plugins PKI-DH
      (authentication), Access-Permissions and AES-GCM-GMAC. The files of the identity (CA,
      certificate, key, CRL, governance, permissions) are added by common/dds from the fleet PKI
      directory made by scripts/fleet-pki; what each topic gets (encryption, signatures) is in
      its governance.
    -->
    <participant profile_name="sunfleet_secure">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_shm</transport_id>
          <transport_id>sunfleet_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- sunfleet_lan with DDS-Security: a fleet across hosts (program option "profile"). -->
    <participant profile_name="sunfleet_lan_secure">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_shm</transport_id>
          <transport_id>sunfleet_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!--
      Across hosts without multicast: every participant is a client of a Fast DDS Discovery Server
      (`fastdds discovery -i 0 -l ADDRESS -p 11811`, Debian's fastdds-tools; server id 0 has the
      GUID prefix below). Discovery goes through the server only; data still flows directly
      between the participants, over every interface. The server is at 127.0.0.1 here: for a
      server on another host, copy this file, put the server's address on the line of the
      RemoteServer locator and point SUNFLEET_QOS_FILE at the copy on every host.
    -->
    <participant profile_name="sunfleet_discovery_client">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>sunfleet_shm</transport_id>
          <transport_id>sunfleet_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration>
              <sec>4</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!--
      Endpoints, one writer and one reader profile per topic; both sides of a topic carry the same
      policies so that they always match. Every reliable writer sends a heartbeat every 100 ms
      while a sample is unacknowledged (Fast DDS's default is 3 s): a lost sample is repaired only
      after the next heartbeat, and a newer one waits behind it. Over a link losing 20 % of its
      packets each way with 100 ms delay (test_lossy_link), plans and commands took 5 to 6 s to
      arrive, so that a drone that had not answered three writes of its plan in 6 s was declared
      lost. Acknowledged writers send no periodic heartbeat, so a healthy link pays nothing.
      Resource limits 0 mean unlimited: Fast DDS's default of 10 instances would cap a reader at 10
      vehicles (or 10 anomaly reports); memory stays bounded by the number of keys times the
      history depth.
    -->

    <!--
      Telemetry: only the newest state matters. Deadline 100 ms (5 periods at the default 50 Hz):
      a silent vehicle is reported long before its 1 s liveliness lease expires.
    -->
    <data_writer profile_name="telemetry_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </period>
        </deadline>
        <!--
          MANUAL_BY_TOPIC: every telemetry sample asserts the vehicle's liveliness. With
          AUTOMATIC, Fast DDS 2.9 never expires a remote writer's lease while another
          participant of the same kind keeps asserting its own (eProsima/Fast-DDS #4373,
          fixed after 2.9): a SIGKILLed vehicle among three was only noticed when its
          participant lease ran out (4 s). A vehicle must publish at least once a lease,
          i.e. run faster than 0.02 times real time at 50 Hz telemetry.
        -->
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>1</sec>
          </lease_duration>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="telemetry_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </period>
        </deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration>
            <sec>1</sec>
          </lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!--
      Camera frames: large, the newest few per vehicle. Reliable, so that a frame that lost a
      fragment on the way is repaired instead of lost: a frame is some 700 kB, a dozen UDP
      datagrams, and over a link losing 20 % of its datagrams (test_lossy_link) best effort lost
      about two frames in three, lines were flown three times and still left panels unseen, and
      the mission ended incomplete; reliable, every frame arrived and no line was flown twice.
      Keep last 4: a frame still being repaired is not pushed out by the next capture. A writer
      never blocks on a slow reader (keep last drops its oldest frame).
    -->
    <data_writer profile_name="camera_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="camera_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>4</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- Mission plans: the current plan of each vehicle, kept for vehicles that (re)join later. -->
    <data_writer profile_name="plan_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="plan_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- Plan acks: every answer matters to the dispatcher that waits for it. -->
    <data_writer profile_name="ack_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="ack_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!--
      Commands: reliable and in order. Volatile on purpose: a vehicle that joins late must not
      replay an old "take off". Depth 10 per vehicle covers any burst an operator can produce.
    -->
    <data_writer profile_name="command_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!--
      Anomaly reports: none may be lost, and a late reader (report store, GUI) gets them all. A
      report is its own instance and every update of it (more sightings) supersedes the last, so
      the history keeps the newest version of each: a late reader gets every report as it stands,
      and the writer's history grows with the number of reports, not with the updates.
    -->
    <data_writer profile_name="anomaly_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="anomaly_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
