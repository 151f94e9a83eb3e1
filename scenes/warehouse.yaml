# A worked example of planning (issue 12, "A worked example"; walk-through in scenes/warehouse.md, "A worked
# example: planning a warehouse"): the building a new user described. 30 x 20 m, concrete shell, four rows
# of selective pallet racking, a plasterboard office with a glass window and a door in the north-east
# corner, six wall anchors (`wall_6`) and an eight-anchor alternative (`wall_8`), two people walking, and
# a robot sweeping the aisles. Materials come from the built-in library (scenes/materials.yaml).
#
# Dimensions (assumptions, chosen as typical of a small warehouse with selective pallet racking; they are
# not measured on any real building):
# - Racks 1.1 m deep: the common frame depth for 1.2 m deep pallets (EUR pallet 1200 x 800 mm, EN 13698-1;
#   the pallet overhangs the frame by about 50 mm front and back).
# - Bays of 2.7 m: the common beam length that holds three EUR pallets side by side (3 x 0.8 m plus the
#   gaps between pallets and uprights); also the rack primitive's default.
# - Racks 6.0 m tall with 4 levels (bottom deck at 0.15 m, then about 1.46 m per level), 70 % filled: an
#   assumption for a small building; the shell is 8 m high so that the racks stand clear of the roof.
# - Aisles 2.9 m wide between the rows (rows on a 4.0 m pitch): about what a reach truck needs (working
#   aisles of roughly 2.7 - 3.1 m are usual for reach trucks; counterbalance trucks need 3.5 m or more).
# - Walls 0.25 m of concrete; office partitions 0.12 m of plasterboard, 3.0 m high, with a ceiling.
name: warehouse
robot_radius: 0.32
walls:
  # Shell: 30 x 20 m, 0.25 m concrete, 8 m high (inner faces at 0.125 and 29.875 / 19.875).
  - {name: south, from: [0, 0], to: [30, 0], thickness: 0.25, height: 8.0, material: concrete}
  - {name: east, from: [30, 0], to: [30, 20], thickness: 0.25, height: 8.0, material: concrete}
  - {name: north, from: [30, 20], to: [0, 20], thickness: 0.25, height: 8.0, material: concrete}
  - {name: west, from: [0, 20], to: [0, 0], thickness: 0.25, height: 8.0, material: concrete}
  # The office, x 23.5 - 29.875, y 15.5 - 19.875: plasterboard, 3 m high. West wall with a window
  # (a 1.0 m sill, 1.2 m of glass from z = 1.0 to 2.2, plasterboard above), south wall with a 1.2 m door.
  - {name: office_west_s, from: [23.5, 15.44], to: [23.5, 16.5], thickness: 0.12, height: 3.0, material: plasterboard}
  - {name: office_window_sill, from: [23.5, 16.5], to: [23.5, 18.5], thickness: 0.12, height: 1.0, material: plasterboard}
  - {name: office_window, from: [23.5, 16.5], to: [23.5, 18.5], thickness: 0.02, height: 1.2, z: 1.0, material: glass}
  - {name: office_window_head, from: [23.5, 16.5], to: [23.5, 18.5], thickness: 0.12, height: 0.8, z: 2.2, material: plasterboard}
  - {name: office_west_n, from: [23.5, 18.5], to: [23.5, 19.875], thickness: 0.12, height: 3.0, material: plasterboard}
  - {name: office_south_w, from: [23.44, 15.5], to: [25.0, 15.5], thickness: 0.12, height: 3.0, material: plasterboard}
  # The door: a 0.04 m wooden leaf, drawn closed for the radio, passable for people and the robot.
  - {name: office_door, from: [25.0, 15.5], to: [26.2, 15.5], thickness: 0.04, height: 2.1, material: wood, passable: true}
  # The lintel and the office ceiling are above every mover (robot_height, the people's heights), so neither
  # the path check nor `coverage`'s reachability flood fill sees them; the radio does.
  - {name: office_door_head, from: [25.0, 15.5], to: [26.2, 15.5], thickness: 0.12, height: 0.9, z: 2.1, material: plasterboard}
  - {name: office_south_e, from: [26.2, 15.5], to: [29.875, 15.5], thickness: 0.12, height: 3.0, material: plasterboard}
obstacles:
  # The office's suspended ceiling, 3.0 - 3.05 m (above the robot and the people, so no path sees it).
  - {name: office_ceiling, type: box, center: [26.69, 17.69, 3.025], size: [6.37, 4.37, 0.05], material: plasterboard}
  - {name: office_desk, type: box, center: [27.5, 18.8, 0.375], size: [1.6, 0.8, 0.75], material: wood}
racks:
  # Four rows along x, 7 bays of 2.7 m = 18.9 m (x 2.5 - 21.4), centred on y = 4, 8, 12, 16.
  # Aisles: south y 0.125 - 3.45, then 4.55 - 7.45, 8.55 - 11.45, 12.55 - 15.45, north 16.55 - 19.875.
  - {name: row_1, from: [2.5, 4.0], to: [21.4, 4.0], depth: 1.1, height: 6.0, levels: 4, bay_width: 2.7, fill: 0.7}
  - {name: row_2, from: [2.5, 8.0], to: [21.4, 8.0], depth: 1.1, height: 6.0, levels: 4, bay_width: 2.7, fill: 0.7}
  - {name: row_3, from: [2.5, 12.0], to: [21.4, 12.0], depth: 1.1, height: 6.0, levels: 4, bay_width: 2.7, fill: 0.7}
  - {name: row_4, from: [2.5, 16.0], to: [21.4, 16.0], depth: 1.1, height: 6.0, levels: 4, bay_width: 2.7, fill: 0.7}
anchor_layouts:
  # What an installer does first: the four corners and the middle of the two long walls, 0.3 m in from the
  # inner faces, at 4.0 m (below the rack tops, above the trucks' loads at the lower levels). The
  # north-east one stands over the office ceiling.
  wall_6:
    - {id: 0, position: [0.3, 0.3, 4.0]}
    - {id: 1, position: [15.0, 0.3, 4.0]}
    - {id: 2, position: [29.7, 0.3, 4.0]}
    - {id: 3, position: [29.7, 19.7, 4.0]}
    - {id: 4, position: [15.0, 19.7, 4.0]}
    - {id: 5, position: [0.3, 19.7, 4.0]}
  # The same six plus the middle of the two short walls, at the west and east ends of the middle aisle
  # (y = 10), looking along it.
  wall_8:
    - {id: 0, position: [0.3, 0.3, 4.0]}
    - {id: 1, position: [15.0, 0.3, 4.0]}
    - {id: 2, position: [29.7, 0.3, 4.0]}
    - {id: 3, position: [29.7, 19.7, 4.0]}
    - {id: 4, position: [15.0, 19.7, 4.0]}
    - {id: 5, position: [0.3, 19.7, 4.0]}
    - {id: 6, position: [0.3, 10.0, 4.0]}
    - {id: 7, position: [29.7, 10.0, 4.0]}
default_layout: wall_6
trajectories:
  # The robot drives every aisle end to end (1.0 m clear of the rack ends), alternating direction, and
  # parks at the north aisle's west end: 5 x 20.9 m + 4 x 4.0-4.2 m = 121 m, 121 s at 1 m/s.
  sweep: {sweep: {aisles: [[[1.5, 1.8], [22.4, 1.8]], [[1.5, 6.0], [22.4, 6.0]], [[1.5, 10.0], [22.4, 10.0]], [[1.5, 14.0], [22.4, 14.0]], [[1.5, 18.2], [22.4, 18.2]]]}, speed: 1.0}
default_trajectory: sweep
people:
  # A picker walking aisle 1-2 back and forth, 0.7 m south of the robot's lane.
  - {name: picker, radius: 0.22, height: 1.75, speed: 1.0, waypoints: [[3.0, 5.3], [20.5, 5.3]]}
  # The clerk: from the office desk out through the door, down the east cross aisle and along the south
  # aisle, and back the same way.
  - {name: clerk, radius: 0.22, height: 1.75, speed: 1.2, waypoints: [[26.0, 18.0], [25.6, 17.0], [25.6, 2.6], [8.0, 2.6], [25.6, 2.6], [25.6, 17.0]]}
zones:
  - {name: south_aisle, rect: [[2.5, 0.125], [21.4, 3.45]]}
  - {name: aisle_1_2, rect: [[2.5, 4.55], [21.4, 7.45]]}
  - {name: aisle_2_3, rect: [[2.5, 8.55], [21.4, 11.45]]}
  - {name: aisle_3_4, rect: [[2.5, 12.55], [21.4, 15.45]]}
  - {name: north_aisle, rect: [[2.5, 16.55], [21.4, 19.875]]}
  - {name: west_cross_aisle, rect: [[0.125, 0.125], [2.5, 19.875]]}
  - {name: east_cross_aisle, rect: [[21.4, 0.125], [29.875, 15.44]]}
  - {name: office, rect: [[23.56, 15.56], [29.875, 19.875]]}
