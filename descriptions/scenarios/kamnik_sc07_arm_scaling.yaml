# Kamnik & Bajd (2007), Fig. 8 (SEEDS SC7): the SC6 PDRAMA run with the arm loads
# multiplied by a factor before they enter the filter (the paper's three values are
# lost; {0.5, 1.0, 1.5} are SEEDS' placeholders). The applied force then obeys
# f_next = f + (1 − factor)·f_sh: below 1 the robot takes over the arms' share, above 1
# it gives it back to them (a seat pushes, never pulls). With S34's force rows the
# filter does this within one 2 kHz period and the arms' PD goes unstable below 1
# (README); the robot force is therefore a random walk of the filter here
# (`force_rows: random_walk`, ours), moved by the measurement rows at the pace Q sets.
# Expected: the share of body-weight support moves monotonically between arms and
# robot with the factor.
name: kamnik_sc07_arm_scaling
title: Kamnik & Bajd (2007) SC7, arm-force scaling
kind: standing
model: ../models/kamnik3.yaml
duration: 5
control_rate: 2000
substeps: 1
output_rate: 200
figures:
  scaling: Kamnik & Bajd (2007) Fig. 8
  shoulder: Kamnik & Bajd (2007) Fig. 8 (arm loads)
  interaction: Kamnik & Bajd (2007) Fig. 8 (support)
standing:
  support: [pdrama]
  scaling: [0.5, 1.0, 1.5]
  filter: ../systems/pdrama.yaml
  seated: [12 deg, -95 deg, 113 deg]
  standing: [3 deg, -5 deg, 2 deg]
  rise: [1.0, 3.5]
  arms: { kp: [20000, 20000, 1500], kd: [2000, 2000, 150] }
  passive: { model: riener_edrich, damping: 1.0 }
  seat: { stiffness: 100000, damping: 3000 }
  noise: { seed: 1, gyro: 0.01, acc: 0.05, force: 2.0, moment: 0.5 }
  ekf: { p0: 1000, q: [1e-8, 1e-6, 1, 0.5, 0.5, 0.01, 0.01], force_rows: random_walk }
