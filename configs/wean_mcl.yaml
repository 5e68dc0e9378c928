# Global localization on the real CMU Wean Hall log, the full smart-localization loop:
# MCL (1000 samples globally, fewer when tracking), dead reckoning as the fallback, the
# paper's monitors and the Hough gate, the shipped net and its behaviours. The map and log
# live outside the repository in ../shared/data (see its README).
#   smartloc run configs/wean_mcl.yaml --steps 200 --out runs/wean
format: 1
name: wean_mcl
description: Seed 001 smart localization on the CMU Wean Hall log (robotdata1)
net: smart_localization
map: ../../shared/data/laser/cmu-wean/wean.dat.gz
source:
  plugin: recorded
  options: {path: ../../shared/data/laser/cmu-wean/robotdata1.log.gz}
localizers:
  - plugin: mcl
  - plugin: dead_reckoning
pose_sources: {localizer: mcl, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
    # Count only beams shorter than expected as corrupted (people in front, ALGORITHMS II.5
    # variant [G]): with the default `all`, map/scan mismatch in this empty hall reads as a
    # crowd, the net enters P12 and, the update being skipped there, never leaves it.
    options: {corruption_mode: front}
  - plugin: hough_gate
behaviours:
  - {plugin: motion}
  - {plugin: pose_source}
  - {plugin: update_gate}
  - {plugin: speech}
  - {plugin: samples}
sensors:
  laser: {offset: [0.25, 0.0, 0.0], max_range: 81.9}
seed: 0
