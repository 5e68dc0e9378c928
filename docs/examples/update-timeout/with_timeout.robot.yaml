# The stuck update of docs/verification.md ("Example: a timeout out of a skipped update"):
# scripted figures keep NotLocSucc + Obstacles coming from cycle 2 on. With the example net
# docs/examples/update_timeout_net.yaml and the update_timeout monitor of this folder, the
# update runs again after 5 s of frame time (shipped_net.robot.yaml: the shipped net keeps it
# skipped to the end). The update_timeout monitor is not installed with smartloc: run this
# config from Python with build_registry(extra=[("update_timeout", update_timeout_monitor)]).
format: 1
name: stuck_update_with_timeout
net: ../update_timeout_net.yaml
source:
  plugin: recorded
  options: {path: stuck.frames.jsonl}
localizers:
  - plugin: replay_figures
    options: {path: stuck.figures.yaml, on_end: repeat_last}
  - plugin: dead_reckoning
pose_sources: {localizer: replay_figures, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
  - plugin: update_timeout
    options: {after_s: 5.0}
behaviours:
  - plugin: motion
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
    options: {speak: false}
  - plugin: samples
seed: 0
