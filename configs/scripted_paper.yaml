# The published runs of seed 001 (Fig. 8 then Fig. 9) end to end through the plugins:
# scripted figures in (replay_figures), events from smart_monitors, markings from the net,
# actions by the behaviours, pose from the source the marking names.
#   smartloc run configs/scripted_paper.yaml --out runs/paper
format: 1
name: scripted_paper
description: Seed 001 Fig. 8 and Fig. 9 figures replayed through the smart-localization net
net: smart_localization
source:
  plugin: recorded
  options: {path: paper/paper.frames.jsonl}
localizers:
  - plugin: replay_figures
    options: {path: paper/paper.figures.yaml}
  - plugin: dead_reckoning
    options: {alpha1: 0.05, alpha2: 0.01, alpha3: 0.05, alpha4: 0.01}
pose_sources: {localizer: replay_figures, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
    options: {v_threshold_mm2: 3.0e7, reliability_min: 0.5, corruption_max: 0.5}
behaviours:
  - plugin: motion
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
    options: {speak: false}
  - plugin: samples
seed: 0
