# Kamnik & Bajd (2007), Fig. 5 (SEEDS SC5): subject MT standing up on her arms alone.
# The planar shank–thigh–HAT model (kamnik3, de Leva for 171 cm, 75 kg) is pinned at
# the ankle; the paralysed legs have Riener & Edrich's passive moments and no active
# ones; the arms are a PD controller (S38) on the shoulders' position and the trunk
# angle, tracking a synthetic reference (ours: the paper's recorded trial is not
# available): seated at seat-off posture until 1 s, a minimum-jerk rise of every joint
# until 3.5 s, standing until 5 s. Until 1 s a position-held seat carries her hips; then
# she leaves it. The gains and passive parameters are our placeholders (E37).
# Expected: she reaches standing on arm forces alone with small trunk tracking error.
name: kamnik_sc05_unsupported
title: Kamnik & Bajd (2007) SC5, unsupported standing-up
kind: standing
model: ../models/kamnik3.yaml
duration: 5
control_rate: 2000
substeps: 1
output_rate: 200
figures:
  shoulder: Kamnik & Bajd (2007) Fig. 5
  stick: Kamnik & Bajd (2007) Fig. 5 (stick figures)
standing:
  support: [unsupported]
  seated: [12 deg, -95 deg, 113 deg]
  standing: [3 deg, -5 deg, 2 deg]
  rise: [1.0, 3.5]
  arms: { kp: [20000, 20000, 1500], kd: [2000, 2000, 150] }
  passive: { model: riener_edrich, damping: 1.0 }
