# A small experiment for the sharding tests: 4 jobs (a baseline, three models) of 10 s runs and a tiny
# network, so 3 shards get 2, 1 and 1 jobs; two models share the office recordings, which the shards
# that run them both generate (the same bytes, which merge checks).
profiles:
  tiny: {train_duration_s: 10, test_duration_s: 10, hidden: 1x8, epochs: 1}
training:
  office: {scene: office, los: train_los, nlos: train_nlos}
  lobby: {scene: lobby, los: train_los, nlos: train_nlos}
feature_sets:
  all: {features: [rx, fp, rssd, std]}
  no_std: {features: [rx, fp, rssd]}
tests: {t: {scene: corridor, layout: '5', trajectory: test}}
tables:
  - {id: A, training: office, feature_sets: [all, no_std], tests: [t]}
  - {id: B, training: lobby, feature_sets: [all], tests: [t]}
