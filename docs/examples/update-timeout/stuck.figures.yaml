# Figures of a robot whose update gets stuck (docs/verification.md, "The update timeout").
# Cycles 0 and 1: localized, nobody around. From cycle 2 on (the last row repeats): the robot
# has been moved, so at the odometry pose most beams disagree with the map (corruption 0.7)
# and the match fails (reliability 0.2): NotLocSucc and Obstacles every cycle, the crowd
# judged at a wrong pose.
format: 1
description: A stuck crowd judgement after a kidnapping
cycles:
  - figures: {v_s_mm2: 1.0e6, reliability: 0.95, corruption: 0.05}
  - figures: {v_s_mm2: 1.0e6, reliability: 0.95, corruption: 0.05}
  - figures: {v_s_mm2: 1.0e6, reliability: 0.2, corruption: 0.7}
