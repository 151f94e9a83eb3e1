# The apartment: a home, the site type most of the eWINE recordings come from (an apartment, a bedroom, a
# kitchen with a living room; ../shared/data/README.md) and where a home robot drives. The other built-in
# scenes are 12-40 m halls with anchors at 1.9-3.3 m. This one is 9 x 7 m under a 2.6 m ceiling, with a
# brick shell and three rooms. The living room is west of a plasterboard wall (x = 5) with two open
# doorways; east of it are a bedroom (south) and a kitchen (north), split by a plasterboard wall with no
# door. Five anchors sit where a home user fixes them: on walls and a shelf, 1.3-2.3 m up. Ranges are
# 0.5-9 m, and NLOS means a light partition, furniture or a person. train_los loops in the living room.
# train_nlos loops in the bedroom, where four anchors sit behind the plasterboard or the brick; only
# anchor 3 is in the room. test visits all three rooms through both doorways. Designed once, from the
# floor plan of a two-room flat. No part of it was tuned to any figure.
name: apartment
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
  # Shell: 9 m x 7 m, 0.25 m brick, 2.6 m high.
  - {name: south, from: [0, 0], to: [9, 0], thickness: 0.25, height: 2.6, material: brick}
  - {name: east, from: [9, 0], to: [9, 7], thickness: 0.25, height: 2.6, material: brick}
  - {name: north, from: [9, 7], to: [0, 7], thickness: 0.25, height: 2.6, material: brick}
  - {name: west, from: [0, 7], to: [0, 0], thickness: 0.25, height: 2.6, material: brick}
  # Plasterboard wall at x = 5 with open doorways (0.9 m) to the bedroom (y 1.8-2.7) and the kitchen (y 4.8-5.7).
  - {name: hall_south, from: [5, 0.125], to: [5, 1.8], thickness: 0.1, height: 2.6, material: plasterboard}
  - {name: hall_middle, from: [5, 2.7], to: [5, 4.8], thickness: 0.1, height: 2.6, material: plasterboard}
  - {name: hall_north, from: [5, 5.7], to: [5, 6.875], thickness: 0.1, height: 2.6, material: plasterboard}
  # Bedroom / kitchen wall, no door.
  - {name: bedroom_kitchen, from: [5.05, 3.5], to: [8.875, 3.5], thickness: 0.1, height: 2.6, material: plasterboard}
obstacles:
  - {name: sofa, type: box, center: [1.5, 5.5, 0.4], size: [2.0, 0.9, 0.8], material: wood}
  - {name: table, type: box, center: [3.0, 2.5, 0.375], size: [1.2, 0.8, 0.75], material: wood}
  - {name: bookshelf, type: box, center: [0.35, 2.0, 0.9], size: [0.4, 1.6, 1.8], material: wood}
  - {name: bed, type: box, center: [7.5, 1.2, 0.25], size: [2.0, 1.6, 0.5], material: wood}
  - {name: wardrobe, type: box, center: [8.55, 2.8, 1.0], size: [0.5, 1.2, 2.0], material: wood}
  - {name: fridge, type: box, center: [8.55, 6.45, 0.9], size: [0.5, 0.6, 1.8], material: metal}
  - {name: counter, type: box, center: [6.8, 6.55, 0.45], size: [2.4, 0.6, 0.9], material: wood}
anchor_layouts:
  default:
    - {id: 0, position: [0.4, 0.4, 2.2]}   # living room, south-west corner, wall
    - {id: 1, position: [4.7, 6.6, 1.8]}   # living room, north-east corner, wall
    - {id: 2, position: [0.4, 6.6, 1.3]}   # living room, north-west, on a shelf
    - {id: 3, position: [8.6, 0.4, 2.0]}   # bedroom, south-east corner, wall
    - {id: 4, position: [5.4, 6.6, 2.3]}   # kitchen, north-west corner, above the counter
default_layout: default
trajectories:
  train_los: {waypoints: [[1.5, 1.0], [4.0, 1.0], [4.0, 4.0], [1.5, 4.0]], speed: 0.4, loop: true}
  train_nlos: {waypoints: [[5.6, 0.7], [5.6, 3.0], [7.8, 3.0], [7.8, 2.5], [6.0, 2.5], [6.0, 0.7]], speed: 0.4, loop: true}
  test: {waypoints: [[1.5, 1.0], [4.0, 1.0], [4.0, 2.25], [6.0, 2.25], [6.0, 0.8], [5.6, 0.8], [5.6, 2.25], [4.2, 2.25], [4.2, 5.25], [8.0, 5.25], [8.0, 4.2], [6.0, 4.2], [6.0, 5.25], [4.2, 5.25], [4.2, 4.0], [1.5, 4.0]], speed: 0.4, loop: true}
default_trajectory: test
people:
  - {name: resident, radius: 0.22, height: 1.7, speed: 0.8, waypoints: [[0.8, 3.2], [4.3, 3.2], [4.3, 4.3], [0.8, 4.3]]}
