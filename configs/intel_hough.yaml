# The Hough gate over the real Intel Research Lab log (910 scans, 180 beams, raw odometry),
# with dead reckoning as the only localizer. The log lives outside the repository in
# ../shared/data (see its README); this path is relative to this file.
#   smartloc run configs/intel_hough.yaml --format json
format: 1
name: intel_hough
description: Polygonal / non-polygonal decisions of the Hough gate on the Intel log
net: smart_localization
source:
  plugin: recorded
  options: {path: ../../shared/data/laser/intel-910-raw.clf.gz}
localizers:
  - plugin: dead_reckoning
pose_sources: {localizer: dead_reckoning, odometry: dead_reckoning}
monitors:
  - plugin: hough_gate
behaviours:
  - {plugin: motion}
  - {plugin: pose_source}
  - {plugin: update_gate}
  - {plugin: speech}
  - {plugin: samples}
sensors:
  laser: {max_range: 81.83}
