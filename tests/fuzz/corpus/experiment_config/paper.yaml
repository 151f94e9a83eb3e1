# The paper's experiment (Shalihan, Liu, Yuen, Section IV) on uwbsim's built-in scenes. This is the
# built-in configuration of `uwbsim experiment`; copy it, edit it, and pass it with --config FILE.
# Every key is documented in scenes/experiments/README.md.
version: 1
seed: 1            # base seed (--seed overrides): training runs use it, test runs seed + 1
rate_hz: 50        # LinkTrack's ranging rate in the paper (Section IV-A1)

# --profile quick (default) is a fast check of the whole protocol; --profile paper uses the paper's
# network (10 x 300, 300 epochs, Section III-B / Table I) and adds the Table I grid.
profiles:
  quick:
    train_duration_s: 300   # per training recording
    test_duration_s: 0      # 0 = one lap of each test trajectory
    hidden: 3x100
    epochs: 10
    hyperparameters: false
  paper:
    train_duration_s: 600
    test_duration_s: 0
    hidden: 10x300
    epochs: 300
    # 300 epochs of the 814,201-parameter network cost about 0.15 ms a row on the 2-core reference
    # machine (portable build, bench/README.md): 8,000 rows (6,400 trained on, 1,600 validated) a model
    # keep all eight models and the Table I grid inside an hour.
    max_rows: 8000
    hyperparameters: true

# Training data: separate LOS and NLOS recordings, each labelled as a whole (the paper's protocol); the
# per-row geometric labels are kept beside them and the report counts the disagreements.
training:
  office: {scene: office, los: train_los, nlos: train_nlos}
  lobby:  {scene: lobby,  los: train_los, nlos: train_nlos}

# The inputs of Tables II-V (the paper's five), plus uwbsim's range-compensated set.
feature_sets:
  all:     {label: All inputs, features: [rx, fp, rssd, std]}
  no_fp:   {label: No FpRssi,  features: [rx, rssd, std]}
  no_rx:   {label: No RxRssi,  features: [fp, rssd, std]}
  no_rssd: {label: No RSSD,    features: [rx, fp, std]}
  no_std:  {label: No STD,     features: [rx, fp, rssd]}
  # uwbsim's range-compensated inputs (model/README.md): the powers relative to the training data's LOS
  # path-loss law, and the STD after removing the window's linear trend (the robot's own motion).
  compensated: {label: compensated, features: [fp_rel, rx_rel, rssd, std_dt]}

tests:
  lobby_5:    {scene: lobby,    layout: default, trajectory: test, label: "lobby, 5 anchors"}
  office_5:   {scene: office,   layout: default, trajectory: test, label: "office, 5 anchors"}
  corridor_5: {scene: corridor, layout: "5",     trajectory: test, label: "corridor, 5 anchors"}
  corridor_8: {scene: corridor, layout: "8",     trajectory: test, label: "corridor, 8 anchors"}
  corridor_9: {scene: corridor, layout: "9",     trajectory: test, label: "corridor, 9 anchors"}

# Each table: a training set, the feature sets of its models, its test runs, and the paper's own
# figures for it (measured on the paper's real data): [row, mean_m, median_m, sd_m, improvement_pct].
tables:
  - id: II
    caption: office-trained models, lobby test, 5 anchors
    training: office
    feature_sets: [all, no_fp, no_rx, no_rssd, no_std, compensated]
    tests: [lobby_5]
    paper:
      - [NWLS, 2.79, 2.65, 1.43, null]
      - [WLS All inputs, 2.32, 2.01, 2.03, 16.93]
      - [WLS No FpRssi, 2.35, 2.03, 2.05, 16.06]
      - [WLS No RxRssi, 2.33, 2.04, 2.00, 16.65]
      - [WLS No RSSD, 2.37, 2.07, 1.92, 15.34]
      - [WLS No STD, 2.44, 2.06, 2.16, 12.75]
  - id: III
    caption: office-trained models, corridor test, 5 anchors
    training: office
    feature_sets: [all, no_fp, no_rx, no_rssd, no_std, compensated]
    tests: [corridor_5]
    paper:
      - [NWLS, 3.41, 2.88, 2.47, null]
      - [WLS All inputs, 2.45, 2.36, 1.39, 27.97]
      - [WLS No FpRssi, 2.65, 2.43, 1.64, 22.09]
      - [WLS No RxRssi, 2.35, 2.26, 1.23, 31.10]
      - [WLS No RSSD, 2.36, 2.28, 1.38, 30.57]
      - [WLS No STD, 2.52, 2.45, 1.36, 25.11]
  - id: IV
    caption: office-trained models, corridor test, 8 anchors
    training: office
    feature_sets: [all, no_fp, no_rx, no_rssd, no_std, compensated]
    tests: [corridor_8]
    paper:
      - [NWLS, 2.97, 2.64, 1.96, null]
      - [WLS All inputs, 1.72, 1.23, 1.53, 41.98]
      - [WLS No FpRssi, 1.75, 1.25, 1.45, 41.14]
      - [WLS No RxRssi, 1.68, 1.21, 1.46, 43.49]
      - [WLS No RSSD, 1.66, 1.20, 1.43, 44.05]
      - [WLS No STD, 1.70, 1.24, 1.36, 42.81]
  - id: V
    caption: office-trained models, corridor test, 9 anchors
    training: office
    feature_sets: [all, no_fp, no_rx, no_rssd, no_std, compensated]
    tests: [corridor_9]
    paper:
      - [NWLS, 3.39, 3.29, 1.75, null]
      - [WLS All inputs, 1.42, 1.18, 0.91, 58.02]
      - [WLS No FpRssi, 1.53, 1.45, 0.92, 54.79]
      - [WLS No RxRssi, 1.50, 1.41, 0.91, 55.72]
      - [WLS No RSSD, 1.50, 1.39, 0.92, 55.62]
      - [WLS No STD, 1.55, 1.45, 0.91, 54.15]
  - id: VI
    caption: lobby-trained model (all inputs), office test, 5 anchors
    training: lobby
    feature_sets: [all, compensated]
    tests: [office_5]
    paper:
      - [NWLS, 2.02, 1.98, 0.67, null]
      - [WLS, 1.14, 0.95, 0.65, 43.64]
  - id: VII
    caption: lobby-trained model (all inputs), corridor test, 5, 8 and 9 anchors
    training: lobby
    feature_sets: [all, compensated]
    tests: [corridor_5, corridor_8, corridor_9]
    paper:
      - [NWLS 5 UWB, 3.41, 2.88, 2.47, null]
      - [WLS 5 UWB, 2.99, 2.75, 2.09, 12.20]
      - [NWLS 8 UWB, 2.97, 2.64, 1.96, null]
      - [WLS 8 UWB, 2.09, 1.53, 1.99, 29.68]
      - [NWLS 9 UWB, 3.39, 3.29, 1.75, null]
      - [WLS 9 UWB, 2.04, 1.77, 1.49, 39.80]

# Table I (--profile paper, or any profile with hyperparameters: true): layers x neurons x epochs,
# trained on `training` with all inputs; accuracy and precision on a held-out 20 %.
hyperparameters:
  training: office
  feature_set: all
  grid: [3x100x100, 3x300x50, 15x100x100, 10x300x50, 10x300x300]
  paper:   # [layers, neurons, epochs, accuracy_pct, precision]
    - [3, 100, 100, 79.96, 0.7886]
    - [3, 300, 50, 83.91, 0.8542]
    - [15, 100, 100, 81.75, 0.8265]
    - [10, 300, 50, 82.64, 0.8288]
    - [10, 300, 300, 93.29, 0.9321]
