# Truck FV1 (follower 1): cyclops-truck --config config/trucks/fv1.yaml
truck_id: 1
link: {port: /dev/ttyTHS0, baud: 921600}   # the UART wired to the OpenCR (or cyclops-opencr-host's pty)
perception: ../perception/sim_wide_lens.yaml
camera: {source: "0", fps: 30, fourcc: YUYV}  # a device, a video file, a pipeline or images:DIR
lidar: {driver: rplidar, port: /dev/ttyUSB0, baud: 256000, scan_mode: express, mounting_yaw_deg: 180}
platoon: {transport: dds, domain_id: 0, dds_config: ../dds/wifi.xml}   # docs/platoon-network.md
control_rate_hz: 30
# Every module's parameters may be set under `params:` (docs/params.md lists them all), the
# truck's measured geometry among them: `params: {geometry: {lidar_forward_m: ..., ...}}`.
# Unset, the defaults hold (the 1/14-scale geometry); `cyclops-truck --print-params` prints them.
