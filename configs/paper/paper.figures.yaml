# Figures of seed 001 (KIST Jinny), section 4.2, replayed cycle by cycle.
# Cycles 0-3: Fig. 8 (a)-(d), from global positioning to local tracking [S].
# Cycles 4-7: Fig. 9 (a)-(d), a crowd gathers around the robot and leaves [S for corruption and
# reliability]. The paper gives no v(s) for Fig. 9; the robot is tracking, so the v(s) of
# Fig. 8 (d) (1,438,415 mm²) is used there [G].
format: 1
description: "Seed 001, Fig. 8 (a)-(d) then Fig. 9 (a)-(d)"
cycles:
  # Fig. 8 (a): samples spread, estimate [4.44, 12.92, 11.25 deg], reliability 12 % -> NotLocSucc
  - figures: {v_s_mm2: 91494439, reliability: 0.12}
    pose: [4.44, 12.92, 0.19635]
  # Fig. 8 (b): reliability 89 % but v(s) above 3e7 -> NotLocSucc
  - figures: {v_s_mm2: 40701845, reliability: 0.89}
    pose: [4.01, 16.45, -0.061087]
  # Fig. 8 (c): samples converged, v(s) below 3e7, reliability 74 % -> LocSucc
  - figures: {v_s_mm2: 29988312, reliability: 0.74}
    pose: [6.37, 22.49, 0.083427]
  # Fig. 8 (d): v(s) 1,438,415, reliability 99 % -> LocSucc
  - figures: {v_s_mm2: 1438415, reliability: 0.99}
    pose: [4.19, 27.86, 1.385791]
  # Fig. 9 (a): one person near, corruption 13.4 %, reliability 80.5 % -> success
  - figures: {v_s_mm2: 1438415, reliability: 0.805, corruption: 0.134}
    pose: [4.19, 27.86, 1.385791]
  # Fig. 9 (b): people gather, corruption about 50 %, reliability 51 % -> still success
  - figures: {v_s_mm2: 1438415, reliability: 0.51, corruption: 0.50}
    pose: [4.19, 27.86, 1.385791]
  # Fig. 9 (c): corruption 55 %, reliability 21.1 % -> NotLocSucc and Obstacles
  - figures: {v_s_mm2: 1438415, reliability: 0.211, corruption: 0.55}
    pose: [4.35, 27.10, 1.2]
  # Fig. 9 (d): people gone, corruption 1.3 %, reliability 97.8 % -> normal again
  - figures: {v_s_mm2: 1438415, reliability: 0.978, corruption: 0.013}
    pose: [4.19, 27.86, 1.385791]
