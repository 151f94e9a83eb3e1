# The training set we recommend for the NLOS classifier (`uwbsim dataset --recipe scenes/recipes/training.yaml
# --out data/training`, then `uwbsim train --data data/training --features fp_rel,rx_rel,rssd,std_dt
# --balance classes`: the recipe's 58 % LOS share is its layouts', not a site's). Format: scenes/recipes/README.md.
#
# Why this mix: a classifier trained on one site learns that site's ranges and powers (issue 10: an
# office-only model calls the corridor's long LOS ranges NLOS). So six built-in scenes are in, each with
# its training and test trajectories: sites with different materials (concrete, brick, glass,
# plasterboard, wood, metal), sizes (a 4 m bedroom and 7 m kitchen, a 9 m apartment, a 12 m office, a 20 m
# lobby, a 40 m corridor) and anchor counts (5, 8, 9), which spreads the measured ranges. The three homes
# (apartment, bedroom, kitchen: eWINE's home site types) add the short ranges: anchors on furniture and
# walls at 0.6-2.3 m, with light partitions, furniture and people as the NLOS (the halls' anchors are
# 1.9-3.3 m up and their nearest LOS range is rarely under 1.5 m). Measured (bench/README.md, "Fidelity",
# 2026-12-23): the bedroom and the kitchen, with the LOS law's ceiling, raised the recommended training's
# eWINE accuracy from 0.840 to 0.854 (mean of training seeds 1-3). Three seeds per run vary the noise, the
# people and the channel draws.
#
# Not in: the built-in workshop and boiler_room (eWINE's industrial site types, metal machinery and plant at
# 1-8 m). Measured (bench/fidelity/run.sh's recommended row, 2026-12-23): added with [train_los, train_nlos,
# test] and seeds 1-3 they lowered the recommended training's eWINE accuracy (bench/README.md, "Fidelity").
#
# randomize: false, measured (bench/fidelity/run.sh, 2026-12-15): with this recipe, domain randomization
# (generate --randomize) lowered the eWINE accuracy of the recommended training from 0.841 to 0.828 (and of
# the paper's unweighted model from 0.801 to 0.780). The recommendation leaves it off; switch it on per run
# to stress-test a model.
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
  - scene: apartment
    trajectories: [train_los, train_nlos, test]
  - scene: bedroom
    trajectories: [train_los, train_nlos, test]
  - scene: kitchen
    trajectories: [train_los, train_nlos, test]
