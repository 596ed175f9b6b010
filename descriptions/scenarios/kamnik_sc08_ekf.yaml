# SEEDS SC8: the PDRAMA filter (descriptions/systems/pdrama.yaml) with S34's force rows,
# the paper's reading, in the SC6 loop. With the position-controlled seat its estimate
# is only observed: the seat's force is a known, time-varying robot force to recover.
# With PDRAMA (factor 1) the robot applies it, and the applied force becomes the running
# sum of the estimation errors (each period applies the last estimate of itself). The
# sensors' noise doubles as R; Q is our placeholder (E33); P0 = 1000 I from the true
# initial state (S30). The filter's unit tests (convergence on synthetic data, F and H
# against central differences, NEES within its chi-square bounds on a consistent run)
# are in tests/tests/systems.rs; here the truth is the plant, not the filter's model,
# so NEES and NIS measure the model's mismatch too.
name: kamnik_sc08_ekf
title: Kamnik & Bajd (2007) SC8, the PDRAMA filter in the loop
kind: standing
model: ../models/kamnik3.yaml
duration: 5
control_rate: 2000
substeps: 1
output_rate: 200
figures:
  filter: SEEDS SC8
  interaction: SEEDS SC8 (support force)
standing:
  support: [position, pdrama]
  scaling: [1.0]
  filter: ../systems/pdrama.yaml
  seated: [12 deg, -95 deg, 113 deg]
  standing: [3 deg, -5 deg, 2 deg]
  rise: [1.0, 3.5]
  arms: { kp: [20000, 20000, 1500], kd: [2000, 2000, 150] }
  passive: { model: riener_edrich, damping: 1.0 }
  seat: { stiffness: 100000, damping: 3000 }
  noise: { seed: 1, gyro: 0.01, acc: 0.05, force: 2.0, moment: 0.5 }
  ekf: { p0: 1000, force_rows: s34 }
