# The corridor (paper Section IV-C): a large L-shaped corridor, 40 m along x and a 20 m branch north,
# with concrete pillars standing out of the walls every 6 m. Anchor layouts 5, 8 and 9 match the
# paper's Tables III-V. The test trajectory drives the whole L and back, so that far anchors are lost and
# the branch anchors are NLOS from the main corridor.
name: corridor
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
  - {name: south, from: [0, 0], to: [40, 0], thickness: 0.25, height: 3.0, material: concrete}
  - {name: north_main, from: [0, 3], to: [37, 3], thickness: 0.25, height: 3.0, material: concrete}
  - {name: west, from: [0, 0], to: [0, 3], thickness: 0.25, height: 3.0, material: concrete}
  - {name: east, from: [40, 0], to: [40, 23], thickness: 0.25, height: 3.0, material: concrete}
  - {name: branch_west, from: [37, 3], to: [37, 23], thickness: 0.25, height: 3.0, material: concrete}
  - {name: branch_north, from: [37, 23], to: [40, 23], thickness: 0.25, height: 3.0, material: concrete}
  # Glass fire doors across the main corridor, and brick rooms behind the north wall.
  - {name: fire_door, from: [20, 0.1], to: [20, 2.9], thickness: 0.03, height: 2.2, material: glass, passable: true}
  - {name: room_wall_1, from: [10, 3], to: [10, 8], thickness: 0.15, height: 3.0, material: brick}
  - {name: room_wall_2, from: [25, 3], to: [25, 8], thickness: 0.15, height: 3.0, material: brick}
obstacles:
  - {name: pillar_s06, type: box, center: [6, 0.3, 1.5], size: [0.4, 0.4, 3.0], material: concrete}
  - {name: pillar_n12, type: box, center: [12, 2.7, 1.5], size: [0.4, 0.4, 3.0], material: concrete}
  - {name: pillar_s18, type: box, center: [18, 0.3, 1.5], size: [0.4, 0.4, 3.0], material: concrete}
  - {name: pillar_n24, type: box, center: [24, 2.7, 1.5], size: [0.4, 0.4, 3.0], material: concrete}
  - {name: pillar_s30, type: box, center: [30, 0.3, 1.5], size: [0.4, 0.4, 3.0], material: concrete}
  - {name: pillar_e12, type: box, center: [39.7, 12, 1.5], size: [0.4, 0.4, 3.0], material: concrete}
  - {name: cabinet, type: box, center: [37.4, 16, 0.9], size: [0.5, 1.2, 1.8], material: metal}
  - {name: bench, type: box, center: [15, 0.45, 0.25], size: [1.8, 0.5, 0.5], material: wood}
# Anchor layouts (scenes/README.md, "Coverage"): anchors 2 and 3 sit in the junction square of the L
# (x 37-40, y 0-3), at its outer and inner corners; from there every point of both legs is in line of
# sight, so they serve the main corridor and the branch alike. Every layout keeps >= 3 anchors in sight
# (or behind nothing but the glass fire door) at every point of the test trajectory.
anchor_layouts:
  "5":
    - {id: 0, position: [2.0, 0.4, 2.5]}
    - {id: 1, position: [14.0, 2.6, 2.2]}
    - {id: 2, position: [39.6, 0.4, 2.8]}
    - {id: 3, position: [37.4, 2.6, 2.4]}
    - {id: 4, position: [38.5, 14.0, 2.7]}
  "8":
    - {id: 0, position: [2.0, 0.4, 2.5]}
    - {id: 1, position: [14.0, 2.6, 2.2]}
    - {id: 2, position: [39.6, 0.4, 2.8]}
    - {id: 3, position: [37.4, 2.6, 2.4]}
    - {id: 4, position: [38.5, 14.0, 2.7]}
    - {id: 5, position: [8.0, 2.6, 2.0]}
    - {id: 6, position: [33.0, 0.4, 2.9]}
    - {id: 7, position: [39.6, 21.5, 2.3]}
  "9":
    - {id: 0, position: [2.0, 0.4, 2.5]}
    - {id: 1, position: [14.0, 2.6, 2.2]}
    - {id: 2, position: [39.6, 0.4, 2.8]}
    - {id: 3, position: [37.4, 2.6, 2.4]}
    - {id: 4, position: [38.5, 14.0, 2.7]}
    - {id: 5, position: [8.0, 2.6, 2.0]}
    - {id: 6, position: [33.0, 0.4, 2.9]}
    - {id: 7, position: [39.6, 21.5, 2.3]}
    - {id: 8, position: [20.5, 2.6, 2.6]}
default_layout: "9"
trajectories:
  test: {waypoints: [[1.0, 1.5], [38.5, 1.5], [38.5, 21.5], [38.4, 1.7], [1.0, 1.7]], speed: 0.8, loop: true}
default_trajectory: test
people:
  - {name: walker_1, radius: 0.22, height: 1.75, speed: 1.2, waypoints: [[3.0, 2.2], [35.0, 2.2]]}
  - {name: walker_2, radius: 0.22, height: 1.70, speed: 1.0, waypoints: [[30.0, 1.0], [5.0, 1.0]]}
  - {name: walker_3, radius: 0.24, height: 1.80, speed: 1.3, waypoints: [[38.0, 4.0], [38.0, 20.0]]}
