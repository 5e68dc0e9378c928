# The stuck update of docs/verification.md ("The update timeout") on the shipped net
# smart_localization: the scripted figures keep NotLocSucc + Obstacles coming from cycle 2 on,
# P12 is left only by NotObstacles, so the update stays skipped to the end of the run
# (with_timeout.robot.yaml: the timeout net and the update_timeout monitor run it again).
#   smartloc run docs/examples/update-timeout/shipped_net.robot.yaml
format: 1
name: stuck_update_shipped_net
net: smart_localization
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
behaviours:
  - plugin: motion
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
    options: {speak: false}
  - plugin: samples
seed: 0
