# Kong et al. (2010), Fig. 10 (SEEDS SC2): sit-to-stand-to-sit in 12 s with actuation,
# β_b = 0.3: seated until 1.3 s, rising until 3.3 s, standing, sitting down slowly from
# 6 s to 10 s, seated. The actuators (placeholders, E23: the paper identifies but does
# not print a, b, c, I) are compensated by eq. 24 in E19's physical signs, the joint
# acceleration a filtered difference of the measured rates. Expected: the knee torque
# smooth through the transitions, with SC1's pattern; while sitting down |a u| < |T|
# (the actuator's resistance helps the extension assist), while standing up |a u| > |T|.
name: kong_sc02_sts_actuated
title: Kong et al. (2010) SC2, sit-to-stand-to-sit, actuated
kind: aquatic
model: ../models/kong7.yaml
duration: 12
output_rate: 200
figures:
  stick: Kong et al. (2010) Fig. 10(a)
  contacts: Kong et al. (2010) Fig. 10(b)
  likelihoods: Kong et al. (2010) Fig. 10(c)
  knee: Kong et al. (2010) Fig. 10(d)
  control: Kong et al. (2010) Fig. 10(e)
  torques: Kong et al. (2010) Figs. 9(d)–(f), 10(d)
aquatic:
  motion: { kind: sit_stand_sit, rise: [1.3, 3.3], sit: [6.0, 10.0] }
  immersion: 0.3
  drag: [exact, published]
  pelvis: stance_legs
  # Joint-referred placeholders for a geared DC drive: 1 N·m per unit command, 1.5 N·m
  # of Coulomb friction smoothed over 0.05 rad/s, 0.8 N·m·s/rad of damping, 0.05 kg·m²
  # of reflected rotor inertia.
  actuator: { torque_constant: 1.0, coulomb: 1.5, viscous: 0.8, inertia: 0.05, sign_width: 0.05 }
