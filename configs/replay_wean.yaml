# Global localization on the CMU Wean Hall log (no ground truth), on the classic wean.dat map
# or on a 5 cm map built from the building's other log (the same settings did best on both;
# docs/mcl.md "The Wean config"). The laser is 25 cm ahead of the robot centre (the CMU reader
# sets it on every scan).
#   smartloc replay ../shared/data/laser/cmu-wean/robotdata1.log.gz \
#       --map ../shared/data/laser/cmu-wean/wean.dat.gz --global \
#       --config configs/replay_wean.yaml --out runs/wean
#   smartloc map build ../shared/data/laser/cmu-wean/robotdata2.log.gz --out runs/wean2
#   smartloc replay ../shared/data/laser/cmu-wean/robotdata1.log.gz \
#       --map runs/wean2/map.yaml --global --config configs/replay_wean.yaml
format: 1
name: replay_wean
description: MCL (likelihood field) global localization on CMU Wean Hall
net: smart_localization
source:
  plugin: recorded
  options: {path: ../../shared/data/laser/cmu-wean/robotdata1.log.gz}
localizers:
  - plugin: mcl
    options:
      sensor_model: likelihood_field
      estimate: mean
      global_samples: 20000
      tracking_samples: 2000
      beams: 90
      likelihood_field: {sigma_hit: 0.2}
      motion: {alpha1: 0.02, alpha2: 0.02, alpha3: 0.02, alpha4: 0.02}
      raycast_method: edt
      global_tempering: 0.05
      refine_steps: [0.05, 1.0]
      # refine: {method: agreement} (the estimate refinement by beam agreement) is left off:
      # on the robotdata2 map it published more wrong absolute poses in 3 of 4 seeds, on
      # same-day maps it raised the share of scans at 80 % by 7-35 points (docs/mcl.md).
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
seed: 0
