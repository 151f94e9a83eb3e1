# The lobby (paper Section IV-B): wider than the office, with one large concrete wall across the room and
# five anchors. The wall makes many ranges NLOS. train_los runs in the band south of the wall with every
# anchor in sight; train_nlos runs north-west of the wall, where it hides the eastern anchors.
name: lobby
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
  # Exterior: 20 m x 14 m, 0.3 m concrete, 4 m high.
  - {name: south, from: [0, 0], to: [20, 0], thickness: 0.3, height: 4.0, material: concrete}
  - {name: east, from: [20, 0], to: [20, 14], thickness: 0.3, height: 4.0, material: concrete}
  - {name: north, from: [20, 14], to: [0, 14], thickness: 0.3, height: 4.0, material: concrete}
  - {name: west, from: [0, 14], to: [0, 0], thickness: 0.3, height: 4.0, material: concrete}
  # The large wall, from the north facade down to y = 5.
  - {name: large_wall, from: [10, 13.85], to: [10, 5.0], thickness: 0.3, height: 4.0, material: concrete}
  - {name: glass_front, from: [14, 13.85], to: [14, 10.0], thickness: 0.02, height: 4.0, material: glass}
obstacles:
  - {name: pillar_w, type: cylinder, center: [5.0, 9.0, 2.0], radius: 0.35, height: 4.0, material: concrete}
  - {name: pillar_e, type: cylinder, center: [15.0, 7.0, 2.0], radius: 0.35, height: 4.0, material: concrete}
  - {name: reception, type: box, center: [16.5, 11.5, 0.55], size: [3.0, 0.8, 1.1], material: wood}
  - {name: kiosk, type: box, center: [6.5, 12.8, 0.9], size: [1.0, 0.6, 1.8], material: metal}
anchor_layouts:
  default:
    - {id: 0, position: [1.0, 1.0, 2.5]}
    - {id: 1, position: [19.0, 1.0, 3.0]}
    - {id: 2, position: [1.0, 8.0, 2.0]}
    - {id: 3, position: [19.0, 8.0, 3.3]}
    - {id: 4, position: [10.0, 0.6, 2.2]}
default_layout: default
trajectories:
  train_los: {waypoints: [[2.0, 2.0], [18.0, 2.0], [18.0, 2.6], [2.0, 2.6]], speed: 0.6, loop: true}
  train_nlos: {waypoints: [[3.0, 10.0], [8.5, 10.0], [8.5, 12.0], [3.0, 12.0]], speed: 0.6, loop: true}
  test: {waypoints: [[2.0, 2.0], [18.0, 2.0], [18.0, 6.5], [12.0, 9.0], [12.0, 12.5], [11.0, 4.0], [8.5, 4.0], [8.5, 12.0], [3.0, 12.0], [3.0, 4.0]], speed: 0.6, loop: true}
default_trajectory: test
people:
  - {name: visitor_1, radius: 0.22, height: 1.75, speed: 1.1, waypoints: [[2.5, 3.5], [17.5, 3.5], [17.5, 4.5], [2.5, 4.5]]}
  - {name: visitor_2, radius: 0.22, height: 1.70, speed: 0.9, waypoints: [[12.0, 6.0], [18.5, 6.0], [18.5, 12.8], [14.6, 12.8], [14.6, 9.5]]}
  - {name: visitor_3, radius: 0.24, height: 1.80, speed: 1.2, waypoints: [[2.0, 6.0], [9.0, 6.0], [9.0, 11.0], [2.0, 11.0]]}
