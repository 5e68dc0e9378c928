# Replaying the Intel Research Lab log (../shared/data/laser, raw odometry) through the
# smart-localization net with MCL. The map is built from the GMapping reference poses when
# `smartloc replay` gets --reference and no --map (docs/replay.md):
#   smartloc replay ../shared/data/laser/intel-910-raw.clf.gz \
#       --reference ../shared/data/laser/intel-910-gmapping.tum.gz \
#       --config configs/replay_intel.yaml --out runs/intel
format: 1
name: replay_intel
description: MCL (likelihood field) + dead reckoning + smart monitors on the Intel log
net: smart_localization
source:
  plugin: recorded
  options: {path: ../../shared/data/laser/intel-910-raw.clf.gz}
localizers:
  - plugin: mcl
    options:
      sensor_model: likelihood_field
      estimate: mean
      global_samples: 20000
      tracking_samples: 2000
      beams: 90
      likelihood_field: {sigma_hit: 0.2}
      motion: {alpha1: 0.01, alpha2: 0.01, alpha3: 0.01, alpha4: 0.01}
      raycast_method: edt
      global_tempering: 0.05
      refine_steps: [0.05, 1.0]
      risf: {global_exponent: 2.0}
  - plugin: dead_reckoning
pose_sources: {localizer: mcl, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
    options:
      raycast_method: edt
      reliability_min: 0.3
      v_threshold_mm2: 1.0e5
      corruption_mode: front
behaviours:
  - plugin: motion
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
  - plugin: samples
sensors:
  laser: {max_range: 81.83}
seed: 0
