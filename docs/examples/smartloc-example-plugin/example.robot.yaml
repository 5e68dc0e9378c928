# A robot config using the example plugin's localizer and monitor with the shipped net.
format: 1
name: example
net: smart_localization
source:
  plugin: recorded
  options: {path: frames.jsonl}
localizers:
  - plugin: wheel_odometry
    options: {start: [1.0, 2.0, 0.0], drift_per_metre: 0.05}
  - plugin: dead_reckoning
monitors:
  - plugin: smart_monitors
  - plugin: proximity
    options: {distance: 0.8, share: 0.3}
behaviours:
  - {plugin: motion}
  - {plugin: pose_source}
  - {plugin: update_gate}
  - {plugin: speech}
  - {plugin: samples}
