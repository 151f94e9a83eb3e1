# A small dataset recipe for the sharding tests: 5 runs of 3 s, so 3 shards get 2, 2 and 1 runs, with a
# parameter range drawn per run (the draws must not depend on the shard).
defaults: {duration_s: 3}
runs:
  - {scene: office, trajectories: [train_los, train_nlos], seeds: [1, 2]}
  - {scene: corridor, layouts: ['5'], seeds: 4, set: {nlos_bias_scale: [0.8, 1.2]}}
