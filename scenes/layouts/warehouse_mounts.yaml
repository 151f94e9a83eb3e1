# Candidate anchor mounts for the warehouse (scenes/warehouse.yaml), for `uwbsim layout-optimize`; the
# walk-through in scenes/warehouse.md, step 3. Form: scenes/README.md, "Candidate mounts".
# Costs are relative installation effort (assumptions, not quotes): 1 for a wall bracket at 4.0 m reached
# from a ladder or scissor lift, 2 for a ceiling drop over an aisle at 7.5 m, which needs a lift and a
# cable run across the roof structure.
scene: warehouse
mounts:
  # The ends of the five aisles on the two short walls (aisle centres y = 1.8, 6.0, 10.0, 14.0, 18.2),
  # 0.3 m in from the walls' inner faces at 4.0 m, as wall_6 and wall_8: they look down the aisles.
  - {position: [0.3, 1.8, 4.0]}
  - {position: [0.3, 6.0, 4.0]}
  - {position: [0.3, 10.0, 4.0]}
  - {position: [0.3, 14.0, 4.0]}
  - {position: [0.3, 18.2, 4.0]}
  - {position: [29.7, 1.8, 4.0]}
  - {position: [29.7, 6.0, 4.0]}
  - {position: [29.7, 10.0, 4.0]}
  - {position: [29.7, 14.0, 4.0]}
  - {position: [29.7, 18.2, 4.0]}   # over the office's ceiling (3.05 m)
segments:
  # The two long walls at 4.0 m, every 4.2 m from corner to corner (8 points each).
  - {from: [0.3, 0.3, 4.0], to: [29.7, 0.3, 4.0], spacing: 4.2}
  - {from: [0.3, 19.7, 4.0], to: [29.7, 19.7, 4.0], spacing: 4.2}
  # Ceiling drops at 7.5 m (above the 6.0 m racks, under the 8.0 m roof) over each aisle's centre line,
  # every 6 m (x = 6, 12, 18).
  - {from: [6.0, 1.8, 7.5], to: [18.0, 1.8, 7.5], spacing: 6.0, cost: 2.0}
  - {from: [6.0, 6.0, 7.5], to: [18.0, 6.0, 7.5], spacing: 6.0, cost: 2.0}
  - {from: [6.0, 10.0, 7.5], to: [18.0, 10.0, 7.5], spacing: 6.0, cost: 2.0}
  - {from: [6.0, 14.0, 7.5], to: [18.0, 14.0, 7.5], spacing: 6.0, cost: 2.0}
  - {from: [6.0, 18.2, 7.5], to: [18.0, 18.2, 7.5], spacing: 6.0, cost: 2.0}
