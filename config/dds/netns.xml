<?xml version="1.0" encoding="UTF-8"?>
<!-- The distributed simulation (scripts/distributed-sim.sh): each truck and the simulator in a
     network namespace of its own, joined by veth pairs to one bridge; inside every namespace
     the platoon's interface is called eth0. Discovery by multicast on that bridge, as on the
     trucks' WiFi (wifi.xml), so the faults injected on a truck's cable hit discovery too. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
