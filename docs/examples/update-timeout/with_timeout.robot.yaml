# The stuck update of docs/verification.md ("The update timeout"): scripted figures keep
# NotLocSucc + Obstacles coming from cycle 2 on. With the shipped timeout net
# nets/smart_localization_timeout.yaml and the built-in update_timeout monitor the update runs
# again after 5 s of frame time (shipped_net.robot.yaml: smart_localization keeps it skipped to
# the end of the run).
#   smartloc run docs/examples/update-timeout/with_timeout.robot.yaml
format: 1
name: stuck_update_with_timeout
net: smart_localization_timeout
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
