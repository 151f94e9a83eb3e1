# The office: the paper's training room (Section IV-A1). An open-plan area with five anchors, and a
# meeting room behind a plasterboard-and-concrete partition. train_los loops in the open area with every
# anchor in sight; train_nlos loops inside the meeting room, where the partition blocks the anchors;
# test mixes both through the door.
name: office
# Material table. Sources (see scenes/README.md): relative permittivity and conductivity from
# ITU-R P.2040-1 Table 3 at 3.99 GHz (DW1000 channel 2); attenuation = 8.686 * sigma * 188.4 / sqrt(eps_r)
# dB/m (low-loss plane wave); reflection loss = Fresnel loss at normal incidence, -20 log10 |(sqrt(eps_r)-1)/(sqrt(eps_r)+1)|.
materials:
  concrete:     {relative_permittivity: 5.24, attenuation_db_per_m: 97.6, reflection_loss_db: 8.1,  color: [0.62, 0.60, 0.56, 0.45]}
  brick:        {relative_permittivity: 3.91, attenuation_db_per_m: 24.6, reflection_loss_db: 9.7,  color: [0.70, 0.38, 0.28, 0.45]}
  plasterboard: {relative_permittivity: 2.73, attenuation_db_per_m: 30.9, reflection_loss_db: 12.2, color: [0.90, 0.88, 0.80, 0.35]}
  wood:         {relative_permittivity: 1.99, attenuation_db_per_m: 24.1, reflection_loss_db: 15.4, color: [0.60, 0.42, 0.22, 0.55]}
  glass:        {relative_permittivity: 6.31, attenuation_db_per_m: 15.0, reflection_loss_db: 7.3,  color: [0.55, 0.80, 0.90, 0.25]}
  # Metal is opaque (assumption: > 1000 dB/m, skin depth of micrometres) and reflects almost fully.
  metal:        {relative_permittivity: 1.0,  attenuation_db_per_m: 2000.0, reflection_loss_db: 1.0, color: [0.55, 0.57, 0.62, 0.70]}
  # A person: an effective medium for the path diffracted around the body (assumption, to be fitted):
  # ~12 dB for a 0.5 m body crossing and ~0.25 m extra path.
  human:        {relative_permittivity: 2.25, attenuation_db_per_m: 24.0, reflection_loss_db: 10.0, color: [0.85, 0.55, 0.45, 0.85]}
walls:
  # Exterior: 12 m x 8 m, 0.2 m concrete, 3 m high.
  - {name: south, from: [0, 0], to: [12, 0], thickness: 0.2, height: 3.0, material: concrete}
  - {name: east, from: [12, 0], to: [12, 8], thickness: 0.2, height: 3.0, material: concrete}
  - {name: north, from: [12, 8], to: [0, 8], thickness: 0.2, height: 3.0, material: concrete}
  - {name: west, from: [0, 8], to: [0, 0], thickness: 0.2, height: 3.0, material: concrete}
  # Meeting-room partition at x = 4 with a 1 m door at y = 3.5 .. 4.5.
  - {name: partition_south, from: [4, 0.1], to: [4, 2.0], thickness: 0.15, height: 3.0, material: concrete}
  - {name: partition_glass, from: [4, 2.0], to: [4, 3.5], thickness: 0.02, height: 3.0, material: glass}
  - {name: partition_north, from: [4, 4.5], to: [4, 7.9], thickness: 0.12, height: 3.0, material: plasterboard}
obstacles:
  - {name: desk_1, type: box, center: [7.0, 1.2, 0.375], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk_2, type: box, center: [9.5, 1.2, 0.375], size: [1.6, 0.8, 0.75], material: wood}
  - {name: shelf, type: box, center: [11.6, 4.0, 1.0], size: [0.4, 2.0, 2.0], material: metal}
  - {name: meeting_table, type: box, center: [2.0, 4.0, 0.37], size: [1.2, 2.4, 0.74], material: wood}
  - {name: pillar, type: cylinder, center: [8.0, 7.3, 1.5], radius: 0.25, height: 3.0, material: concrete}
anchor_layouts:
  default:
    - {id: 0, position: [4.5, 0.5, 2.4]}
    - {id: 1, position: [11.5, 0.5, 2.7]}
    - {id: 2, position: [11.5, 7.5, 2.1]}
    - {id: 3, position: [4.5, 7.5, 2.9]}
    - {id: 4, position: [8.0, 0.4, 1.9]}
default_layout: default
trajectories:
  train_los: {waypoints: [[6.0, 2.5], [10.0, 2.5], [10.0, 6.0], [6.0, 6.0]], speed: 0.5, loop: true}
  train_nlos: {waypoints: [[1.0, 1.0], [3.2, 1.0], [3.2, 7.0], [1.0, 7.0]], speed: 0.5, loop: true}
  test: {waypoints: [[1.0, 1.5], [3.0, 1.5], [3.0, 4.0], [6.0, 4.0], [10.0, 2.6], [10.0, 6.0], [6.0, 6.0], [5.0, 4.0], [3.0, 4.0], [3.0, 6.5], [1.0, 6.5]], speed: 0.5, loop: true}
default_trajectory: test
people:
  - {name: colleague, radius: 0.22, height: 1.75, speed: 1.0, waypoints: [[5.0, 3.0], [10.5, 3.0], [10.5, 5.5], [5.0, 5.5]]}
