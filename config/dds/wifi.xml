<?xml version="1.0" encoding="UTF-8"?>
<!-- The platoon on WiFi: every truck's Jetson and the centre's laptop on one wireless network,
     discovery by multicast. Set the interface to the machine's WiFi device (`ip link`); on a
     network that drops multicast, set AllowMulticast to false and list every member's address
     under Peers instead. Keep each platoon on a domain of its own (platoon.domain_id). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="wlan0"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
