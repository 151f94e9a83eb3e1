format: uwbsim-linktrack-anchors
version: 1
frame: W
anchors:
  - {id: 0, p_WA: [0.0, 0.0, 2.5]}
  - {id: 1, p_WA: [10.0, 0.0, 2.5]}
  - {id: 2, p_WA: [10.0, 8.0, 2.5]}
  - {id: 3, p_WA: [0.0, 8.0, 2.5]}
