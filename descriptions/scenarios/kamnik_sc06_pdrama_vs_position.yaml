# Kamnik & Bajd (2007), Figs. 6–7 (SEEDS SC6): the SC5 subject and reference, supported
# either by a seat that follows the hip's path of the reference (position control, the
# robot as master; the paper's baseline is a measured trial, ours is simulated) or by the
# PDRAMA robot: at every 2 kHz period the EKF (descriptions/systems/pdrama.yaml) fuses
# the trunk gyro and accelerometers and the shoulder and hip loads, and the robot applies
# its estimate of the missing force at the hip (ideal force control, S39). Both sit on
# the position-held seat until 1 s; the sensors' noise doubles as the filter's R, and
# its Q and P0 = 1000 I are our placeholders (E33). The robot force is a random walk of
# the filter (`force_rows: random_walk`, ours): with S34's rows the applied force is the
# running sum of the estimation errors (kamnik_sc08_ekf shows it; README).
# Expected: the position-controlled seat shows an interaction-force peak at the start
# of rising that PDRAMA does not; with PDRAMA the arms work harder at the initiation;
# the robot supports mainly vertically; both complete the rise.
name: kamnik_sc06_pdrama_vs_position
title: Kamnik & Bajd (2007) SC6, PDRAMA against a position-controlled seat
kind: standing
model: ../models/kamnik3.yaml
duration: 5
control_rate: 2000
substeps: 1
output_rate: 200
figures:
  shoulder: Kamnik & Bajd (2007) Fig. 6
  interaction: Kamnik & Bajd (2007) Fig. 7
  stick: Kamnik & Bajd (2007) Fig. 6 (stick figures)
  filter: SEEDS SC8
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
  ekf: { p0: 1000, q: [1e-8, 1e-6, 1, 0.5, 0.5, 0.01, 0.01], force_rows: random_walk }
