# Candidate anchor mounts for the corridor (scenes/corridor.yaml), for `uwbsim layout-optimize`: the nine
# positions of the built-in "9" layout (ids 0..8, the same ids) plus mounts sampled along the inner wall of
# the long leg and along the short leg. Form: scenes/README.md, "Candidate mounts".
scene: corridor
mounts:
  - {id: 0, position: [2.0, 0.4, 2.5]}
  - {id: 1, position: [14.0, 2.6, 2.2]}
  - {id: 2, position: [39.6, 0.4, 2.8]}
  - {id: 3, position: [37.4, 2.6, 2.4]}
  - {id: 4, position: [38.5, 14.0, 2.7]}
  - {id: 5, position: [8.0, 2.6, 2.0]}
  - {id: 6, position: [33.0, 0.4, 2.9]}
  - {id: 7, position: [39.6, 21.5, 2.3]}
  - {id: 8, position: [20.5, 2.6, 2.6]}
segments:
  - {from: [9.0, 0.4, 2.6], to: [27.0, 0.4, 2.6], spacing: 6.0, cost: 1.5}   # the long leg's south wall
  - {from: [37.4, 6.0, 2.6], to: [37.4, 18.0, 2.6], spacing: 6.0, cost: 1.5}   # the short leg's west wall
