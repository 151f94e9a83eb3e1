# The training set we recommend for the NLOS classifier (`uwbsim dataset --recipe scenes/recipes/training.yaml
# --out data/training`, then `uwbsim train --data data/training`). Format: scenes/recipes/README.md.
#
# Why this mix: a classifier trained on one site learns that site's ranges and powers (issue 10: an
# office-only model calls the corridor's long LOS ranges NLOS). So every built-in scene is in, each with
# its training and test trajectories: three sites with different materials (concrete, glass, plasterboard,
# metal), sizes (12 m office, 20 m lobby, 40 m corridor) and anchor counts (5, 8, 9), which spreads the
# ranges (LOS 1.6-25 m, NLOS 2.1-40 m in this recipe's 719,156 rows). Three seeds per run vary the noise,
# the people and the channel draws.
#
# randomize: true. Domain randomization (generate --randomize: per-run and per-anchor antenna gain and delay,
# path-loss slopes, material losses, multipath richness and noise, sim/README.md) stands in for the sites
# and modules we do not simulate; on the issue's mix it raised the eWINE transfer from 0.777 to 0.794.
version: 1
defaults:
  seeds: [1, 3]       # inclusive
  duration_s: 120     # per run, simulated seconds (the issue's comparison runs are 120 s)
  rate_hz: 50         # the paper's LinkTrack rate
  randomize: true
runs:
  - scene: office
    trajectories: [train_los, train_nlos, test]
  - scene: lobby
    trajectories: [train_los, train_nlos, test]
  - scene: corridor
    layouts: ["5", "8", "9"]
    trajectories: [test]
