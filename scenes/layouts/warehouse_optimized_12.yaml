# uwbsim layout-optimize: 12 of 41 mounts in scenes/layouts/warehouse_mounts.yaml, objective availability = 0.0088
scene: warehouse
anchor_layouts:
  optimized_12:
    - {id: 2, position: [0.300, 10.000, 4.000]}   # mounts[2], cost 1.00
    - {id: 3, position: [0.300, 14.000, 4.000]}   # mounts[3], cost 1.00
    - {id: 4, position: [0.300, 18.200, 4.000]}   # mounts[4], cost 1.00
    - {id: 5, position: [29.700, 1.800, 4.000]}   # mounts[5], cost 1.00
    - {id: 6, position: [29.700, 6.000, 4.000]}   # mounts[6], cost 1.00
    - {id: 7, position: [29.700, 10.000, 4.000]}   # mounts[7], cost 1.00
    - {id: 14, position: [17.100, 0.300, 4.000]}   # segments[0] point 4, cost 1.00
    - {id: 22, position: [17.100, 19.700, 4.000]}   # segments[1] point 4, cost 1.00
    - {id: 26, position: [6.000, 1.800, 7.500]}   # segments[2] point 0, cost 2.00
    - {id: 29, position: [6.000, 6.000, 7.500]}   # segments[3] point 0, cost 2.00
    - {id: 37, position: [18.000, 14.000, 7.500]}   # segments[5] point 2, cost 2.00
    - {id: 40, position: [18.000, 18.200, 7.500]}   # segments[6] point 2, cost 2.00
