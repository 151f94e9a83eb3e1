# Anchor positions for a LinkTrack NodeFrame2 log (frames do not carry them).
# p_WA: anchor position in the world frame W (x forward, y left, z up), metres.
format: uwbsim-linktrack-anchors
version: 1
frame: W
anchors:
  - {id: 0, p_WA: [4.5, 0.5, 2.4]}
  - {id: 1, p_WA: [11.5, 0.5, 2.7]}
  - {id: 2, p_WA: [11.5, 7.5, 2.1]}
  - {id: 3, p_WA: [4.5, 7.5, 2.9]}
  - {id: 4, p_WA: [8.0, 0.4, 1.9]}
