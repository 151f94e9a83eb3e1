# A planned layout for the office (scenes/office.yaml): six anchors on the ceiling at 2.8 m, two in the
# meeting room and four in the corners of the open area, instead of the built-in five at mixed heights.
# Checked by `uwbsim layout-check --scene office --anchors-file scenes/layouts/office_ceiling_6.yaml ...`
# (README.md, "Regression-testing an anchor layout"). Form: scenes/README.md, "Planned layouts".
scene: office
anchor_layouts:
  ceiling_6:
    - {id: 0, position: [0.6, 0.6, 2.8]}     # meeting room, south-west corner
    - {id: 1, position: [3.4, 7.4, 2.8]}     # meeting room, north-east corner
    - {id: 2, position: [4.6, 0.6, 2.8]}     # open area, beside the partition
    - {id: 3, position: [11.4, 0.6, 2.8]}
    - {id: 4, position: [11.4, 7.4, 2.8]}
    - {id: 5, position: [4.6, 7.4, 2.8]}
