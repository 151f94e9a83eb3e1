# The kitchen with a living room: eWINE's "kitchen with a living room" site type
# (../shared/data/README.md), an open-plan 7.4 x 4.6 m room under a 2.5 m ceiling. Brick shell; a
# plasterboard partition (x = 3.8) runs from the south wall to y = 2.0, and the room is open north of it.
# Living room (west): a TV on a low stand, a coffee table, a sofa, a bookshelf, a dining table. Kitchen
# (east): a run of base units along the east wall with an oven in it, a fridge-freezer, an island. The
# units and the island are what they are: 18 mm carcass panels under a 40 mm worktop, hollow (their
# contents are not modelled). Five anchors where a home user puts them: on the worktop (1.0 m), on the TV
# stand (0.6 m), on the partition (1.5 m), on top of the bookshelf (2.0 m) and of the fridge (1.95 m).
# train_los loops round the coffee table, train_nlos round the island (the living room's anchors behind
# the partition, the worktop's behind the island), test drives both through the opening. Designed once,
# from the floor plan of an open-plan flat; no part of it was tuned to any figure.
name: kitchen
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
  # Shell: 7.4 m x 4.6 m, 0.25 m brick, 2.5 m high.
  - {name: south, from: [0, 0], to: [7.4, 0], thickness: 0.25, height: 2.5, material: brick}
  - {name: east, from: [7.4, 0], to: [7.4, 4.6], thickness: 0.25, height: 2.5, material: brick}
  - {name: north, from: [7.4, 4.6], to: [0, 4.6], thickness: 0.25, height: 2.5, material: brick}
  - {name: west, from: [0, 4.6], to: [0, 0], thickness: 0.25, height: 2.5, material: brick}
  - {name: partition, from: [3.8, 0.125], to: [3.8, 2.0], thickness: 0.1, height: 2.5, material: plasterboard}
obstacles:
  # Living room.
  - {name: tv_stand, type: box, center: [1.5, 0.325, 0.25], size: [1.2, 0.4, 0.5], material: wood}
  - {name: tv, type: box, center: [1.5, 0.35, 0.85], size: [1.1, 0.05, 0.65], material: metal}
  - {name: coffee_table, type: box, center: [1.5, 1.55, 0.225], size: [1.0, 0.5, 0.45], material: wood}
  - {name: sofa_seat, type: box, center: [1.5, 2.975, 0.225], size: [2.0, 0.75, 0.45], material: wood}
  - {name: sofa_back, type: box, center: [1.5, 3.425, 0.425], size: [2.0, 0.15, 0.85], material: wood}
  - {name: bookshelf, type: box, center: [0.3, 3.8, 0.95], size: [0.35, 1.2, 1.9], material: wood}
  - {name: dining_table, type: box, center: [3.1, 3.75, 0.375], size: [0.8, 0.9, 0.75], material: wood}
  # Kitchen: the island (carcass panels and worktop), the base units along the east wall (front panel and
  # worktop; the wall is their back), the oven in them, the fridge-freezer.
  - {name: island_south, type: box, center: [5.2, 1.409, 0.43], size: [0.8, 0.018, 0.86], material: wood}
  - {name: island_north, type: box, center: [5.2, 2.991, 0.43], size: [0.8, 0.018, 0.86], material: wood}
  - {name: island_west, type: box, center: [4.809, 2.2, 0.43], size: [0.018, 1.564, 0.86], material: wood}
  - {name: island_east, type: box, center: [5.591, 2.2, 0.43], size: [0.018, 1.564, 0.86], material: wood}
  - {name: island_top, type: box, center: [5.2, 2.2, 0.88], size: [0.8, 1.6, 0.04], material: wood}
  - {name: units_front, type: box, center: [6.684, 1.8625, 0.43], size: [0.018, 3.475, 0.86], material: wood}
  - {name: units_top, type: box, center: [6.975, 1.8625, 0.88], size: [0.6, 3.475, 0.04], material: wood}
  - {name: oven, type: box, center: [6.99, 1.8, 0.43], size: [0.57, 0.6, 0.86], material: metal}
  - {name: fridge, type: box, center: [6.9375, 4.1125, 0.925], size: [0.675, 0.725, 1.85], material: metal}
anchor_layouts:
  default:
    - {id: 0, position: [7.0, 0.4, 1.0]}    # kitchen, on the worktop in the south-east corner
    - {id: 1, position: [6.95, 4.1, 1.95]}  # kitchen, on top of the fridge-freezer
    - {id: 2, position: [0.3, 3.8, 2.0]}    # living room, on top of the bookshelf
    - {id: 3, position: [2.3, 0.3, 0.6]}    # living room, on the TV stand beside the TV
    - {id: 4, position: [3.7, 1.0, 1.5]}    # living room, on the partition
default_layout: default
trajectories:
  train_los: {waypoints: [[0.5, 0.9], [3.35, 0.9], [3.35, 2.2], [0.5, 2.2]], speed: 0.4, loop: true}
  train_nlos: {waypoints: [[4.3, 1.0], [6.1, 1.0], [6.1, 3.7], [4.3, 3.7]], speed: 0.4, loop: true}
  test: {waypoints: [[0.5, 0.9], [3.35, 0.9], [3.35, 2.45], [4.3, 2.45], [4.3, 1.0], [6.1, 1.0], [6.1, 3.7], [4.3, 3.7], [4.3, 2.45], [3.35, 2.45], [3.35, 2.2], [0.5, 2.2]], speed: 0.4, loop: true}
default_trajectory: test
people:
  - {name: cook, radius: 0.22, height: 1.7, speed: 0.6, waypoints: [[6.1, 0.8], [6.1, 3.3], [4.4, 3.3], [4.4, 0.8]]}
  - {name: resident, radius: 0.22, height: 1.75, speed: 0.7, waypoints: [[0.6, 2.25], [3.3, 2.25], [3.3, 1.0], [0.6, 1.0]]}
