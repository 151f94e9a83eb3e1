# The training set we recommend for the NLOS classifier (`uwbsim dataset --recipe scenes/recipes/training.yaml
# --out data/training`, then `uwbsim train --data data/training --features fp_rel,rx_rel,rssd,std_dt
# --balance classes`: the recipe's 68 % LOS share is its layouts', not a site's). Format: scenes/recipes/README.md.
#
# Why this mix: a classifier trained on one site learns that site's ranges and powers (issue 10: an
# office-only model calls the corridor's long LOS ranges NLOS). So every built-in scene is in, each with
# its training and test trajectories: three sites with different materials (concrete, glass, plasterboard,
# metal), sizes (12 m office, 20 m lobby, 40 m corridor) and anchor counts (5, 8, 9), which spreads the
# ranges (LOS 1.6-25 m, NLOS 2.1-40 m in this recipe's 719,156 rows). Three seeds per run vary the noise,
# the people and the channel draws.
#
# randomize: false, measured (bench/fidelity/run.sh, 2026-12-15): with this recipe, domain randomization
# (generate --randomize) lowered the MLP's accuracy on all of eWINE from 0.778 to 0.752, though on the
# issue's smaller mix it raised it (0.777 -> 0.794). Until randomized runs transfer better on the full
# recipe, the recommendation leaves it off; switch it on per run to stress-test a model.
version: 1
defaults:
  seeds: [1, 3]       # inclusive
  duration_s: 120     # per run, simulated seconds (the issue's comparison runs are 120 s)
  rate_hz: 50         # the paper's LinkTrack rate
  randomize: false
runs:
  - scene: office
    trajectories: [train_los, train_nlos, test]
  - scene: lobby
    trajectories: [train_los, train_nlos, test]
  - scene: corridor
    layouts: ["5", "8", "9"]
    trajectories: [test]
