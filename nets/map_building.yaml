# yaml-language-server: $schema=../docs/net.schema.json
format: 1
name: map_building
description: >-
  Map building of seed 001 (section 2.1): every scan is registered against the earlier scans
  of the local region and accumulated into the HIMM grid. Two subsystems, one token each.
  M1/M2 decide the registration method from the Hough gate: on a polygonal scan the geometric
  pattern matching (Hough line angles, ASF) is added to the range-image similarity; on a
  non-polygonal one scan matching alone is used. A1/A2 decide whether the scan is accepted:
  the registration raises Registered when its certainty reaches the threshold, else
  RegistrationFailed, and a discarded scan does not enter the map. Each scan is one cycle:
  first the gate's event, then the registration's.

places:
  - {id: M1, label: "Scan matching only (non-polygonal surroundings)", tokens: 1}
  - {id: M2, label: "Scan matching and feature matching (polygonal surroundings)"}
  - {id: A1, label: "Scan accepted: it enters the map", tokens: 1}
  - {id: A2, label: "Scan discarded: certainty below the threshold"}

transitions:
  - id: p1
    label: "Event: Polygonal (a Hough feature above the threshold)"
    event: Polygonal
    in: [M1]
    out: [M2]
  - id: p2
    label: "Event: NotPolygonal (no Hough feature)"
    event: NotPolygonal
    in: [M2]
    out: [M1]
  - id: r1
    label: "Event: Registered (certainty at or above the threshold)"
    event: Registered
    in: [A2]
    out: [A1]
  - id: r2
    label: "Event: RegistrationFailed (certainty below the threshold)"
    event: RegistrationFailed
    in: [A1]
    out: [A2]

actions:
  M1: {feature_matching: false}
  M2: {feature_matching: true}
  A1: {scan: accept}
  A2: {scan: discard}

properties:
  - name: one_safe
    formula: safe
    graph: plain
    description: Every place holds at most one token.
  - name: deadlock_free
    formula: deadlock_free
    graph: plain
    description: Every marking enables some event transition.
  - name: one_method
    formula: "AG (M1 + M2 == 1)"
    description: Exactly one registration method is chosen at any time.
  - name: one_decision
    formula: "AG (A1 + A2 == 1)"
    description: A scan is either accepted or discarded, never both.
  - name: polygonal_uses_features
    formula: "AG AX[Polygonal] M2"
    description: After a polygonal scan the feature matching is on, whatever came before.
  - name: failed_scan_discarded
    formula: "AG AX[RegistrationFailed] A2"
    description: A scan that failed registration never enters the map.
  - name: registered_scan_accepted
    formula: "AG AX[Registered] A1"
    description: A registered scan always enters the map.
