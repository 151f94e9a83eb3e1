# uwbsim layout-optimize: 8 of 41 mounts in scenes/layouts/warehouse_mounts.yaml, objective availability = 0.1204
scene: warehouse
anchor_layouts:
  optimized_8:
    - {id: 5, position: [29.700, 1.800, 4.000]}   # mounts[5], cost 1.00
    - {id: 7, position: [29.700, 10.000, 4.000]}   # mounts[7], cost 1.00
    - {id: 10, position: [0.300, 0.300, 4.000]}   # segments[0] point 0, cost 1.00
    - {id: 11, position: [4.500, 0.300, 4.000]}   # segments[0] point 1, cost 1.00
    - {id: 18, position: [0.300, 19.700, 4.000]}   # segments[1] point 0, cost 1.00
    - {id: 21, position: [12.900, 19.700, 4.000]}   # segments[1] point 3, cost 1.00
    - {id: 37, position: [18.000, 14.000, 7.500]}   # segments[5] point 2, cost 2.00
    - {id: 40, position: [18.000, 18.200, 7.500]}   # segments[6] point 2, cost 2.00
