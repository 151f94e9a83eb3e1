# The bedroom: eWINE's "bedroom" site type (../shared/data/README.md), a 4 x 3.75 m double bedroom and
# the 1.4 m landing outside it, under a 2.5 m ceiling. Brick shell; the bedroom and the landing are split
# by a plasterboard partition (x = 4.2) with one open doorway. A bed with a headboard against the west
# wall, two bedside tables, a wardrobe in the south-east corner (18 mm panels, hollow), a desk against the
# partition; a shoe cabinet on the landing. Five anchors where a home user puts them: on a bedside table
# (0.7 m) and on the desk (0.85 m), on the bedroom's north-west wall (2.1 m), on the landing's wall
# (1.9 m) and on the shoe cabinet (1.1 m). A tag at 0.8 m passes 0.5-2 m from the low anchors, and the
# partition, the wardrobe and a person stand between it and them. train_los loops round the foot of the
# bed (the landing's anchors behind the partition), train_nlos walks the landing (the bedroom's anchors
# behind it), test drives both through the doorway. Designed once, from the floor plan of a
# two-bedroom flat's main bedroom; no part of it was tuned to any figure.
name: bedroom
# Material table: the library's (scenes/materials.yaml: ITU-R P.2040-1 Table 3 at 3.99 GHz, DW1000
# channel 2), carried in the file as the other built-ins do.
materials:
  concrete:     {relative_permittivity: 5.24, attenuation_db_per_m: 97.6, reflection_loss_db: 8.1,  color: [0.62, 0.60, 0.56, 0.45]}
  brick:        {relative_permittivity: 3.91, attenuation_db_per_m: 24.6, reflection_loss_db: 9.7,  color: [0.70, 0.38, 0.28, 0.45]}
  plasterboard: {relative_permittivity: 2.73, attenuation_db_per_m: 30.9, reflection_loss_db: 12.2, color: [0.90, 0.88, 0.80, 0.35]}
  wood:         {relative_permittivity: 1.99, attenuation_db_per_m: 24.1, reflection_loss_db: 15.4, color: [0.60, 0.42, 0.22, 0.55]}
  glass:        {relative_permittivity: 6.31, attenuation_db_per_m: 15.0, reflection_loss_db: 7.3,  color: [0.55, 0.80, 0.90, 0.25]}
  metal:        {relative_permittivity: 1.0,  attenuation_db_per_m: 2000.0, reflection_loss_db: 1.0, color: [0.55, 0.57, 0.62, 0.70]}
  human:        {relative_permittivity: 2.25, attenuation_db_per_m: 24.0, reflection_loss_db: 10.0, color: [0.85, 0.55, 0.45, 0.85]}
walls:
  # Shell: 5.8 m x 4.0 m, 0.25 m brick, 2.5 m high.
  - {name: south, from: [0, 0], to: [5.8, 0], thickness: 0.25, height: 2.5, material: brick}
  - {name: east, from: [5.8, 0], to: [5.8, 4.0], thickness: 0.25, height: 2.5, material: brick}
  - {name: north, from: [5.8, 4.0], to: [0, 4.0], thickness: 0.25, height: 2.5, material: brick}
  - {name: west, from: [0, 4.0], to: [0, 0], thickness: 0.25, height: 2.5, material: brick}
  # Plasterboard partition at x = 4.2 with an open doorway (0.9 m) at y 2.8-3.7.
  - {name: partition_south, from: [4.2, 0.125], to: [4.2, 2.8], thickness: 0.1, height: 2.5, material: plasterboard}
  - {name: partition_north, from: [4.2, 3.7], to: [4.2, 3.875], thickness: 0.1, height: 2.5, material: plasterboard}
obstacles:
  # A double bed (2.0 x 1.6 m, mattress top at 0.5 m) and its headboard (to 1.1 m).
  - {name: bed, type: box, center: [1.125, 2.0, 0.25], size: [2.0, 1.6, 0.5], material: wood}
  - {name: headboard, type: box, center: [0.175, 2.0, 0.55], size: [0.05, 1.7, 1.1], material: wood}
  - {name: bedside_south, type: box, center: [0.35, 0.9, 0.3], size: [0.45, 0.45, 0.6], material: wood}
  - {name: bedside_north, type: box, center: [0.35, 3.1, 0.3], size: [0.45, 0.45, 0.6], material: wood}
  # A 1.2 m wardrobe, 0.6 m deep and 2.1 m high, as what it is: two 18 mm side panels and two doors (the
  # back is the wall's face); the clothes inside are not modelled.
  - {name: wardrobe_west, type: box, center: [2.909, 0.425, 1.05], size: [0.018, 0.6, 2.1], material: wood}
  - {name: wardrobe_east, type: box, center: [4.091, 0.425, 1.05], size: [0.018, 0.6, 2.1], material: wood}
  - {name: wardrobe_doors, type: box, center: [3.5, 0.716, 1.05], size: [1.2, 0.018, 2.1], material: wood}
  # A desk against the partition, 1.2 x 0.6 m, 0.75 m high (a top over a drawer pedestal, as one box).
  - {name: desk, type: box, center: [3.85, 1.9, 0.375], size: [0.6, 1.2, 0.75], material: wood}
  # The landing's shoe cabinet, 1.0 m high.
  - {name: shoe_cabinet, type: box, center: [5.5, 0.6, 0.5], size: [0.35, 0.95, 1.0], material: wood}
anchor_layouts:
  default:
    - {id: 0, position: [0.3, 0.9, 0.7]}    # bedroom, on the south bedside table
    - {id: 1, position: [4.0, 2.35, 0.85]}  # bedroom, on the desk against the partition
    - {id: 2, position: [0.2, 3.75, 2.1]}   # bedroom, north-west corner, wall
    - {id: 3, position: [5.6, 3.75, 1.9]}   # landing, north-east corner, wall
    - {id: 4, position: [5.5, 0.3, 1.1]}    # landing, on the shoe cabinet
default_layout: default
trajectories:
  train_los: {waypoints: [[0.95, 0.6], [2.48, 0.6], [2.48, 1.15], [3.1, 1.15], [3.1, 3.35], [1.0, 3.35], [2.48, 3.35], [2.48, 0.7]], speed: 0.4, loop: true}
  train_nlos: {waypoints: [[4.8, 0.5], [4.8, 3.5], [5.3, 3.5], [5.3, 1.7], [4.8, 1.7]], speed: 0.4, loop: true}
  test: {waypoints: [[0.95, 0.6], [2.48, 0.6], [2.48, 3.35], [1.0, 3.35], [2.48, 3.25], [4.8, 3.25], [4.8, 0.5], [4.8, 3.25], [3.1, 3.25], [3.1, 1.15], [2.48, 1.15], [2.48, 0.6]], speed: 0.4, loop: true}
default_trajectory: test
people:
  - {name: resident, radius: 0.22, height: 1.7, speed: 0.7, waypoints: [[2.4, 0.6], [2.4, 3.3], [3.2, 3.3], [3.2, 1.2], [2.4, 1.2]]}
  - {name: visitor, radius: 0.22, height: 1.75, speed: 0.8, waypoints: [[4.75, 0.6], [4.75, 3.25], [3.3, 3.25], [4.75, 3.25], [4.75, 3.45]]}
