# Kong et al. (2010), Fig. 9 (SEEDS SC1): sit-to-stand-to-sit in 6 s, the buoyancy and
# drag torques of both sub-models computed and blended but not applied (actuators off),
# β_b = 0.5. The motion and contact forces are synthetic (ours, the paper plots its
# subject's): seated until 0.5 s, rising until 2.3 s (the seat unloading over its first
# 55 %), standing, sitting down from 3.5 s to 5.5 s, seated. Expected: f_sat ≈ 1 and the
# torques ≈ 0 while seated; fast but continuous changes through unloading and loading;
# the knee torque extends (negative) while standing; drag small against buoyancy.
name: kong_sc01_sts_computed
title: Kong et al. (2010) SC1, sit-to-stand-to-sit, torques computed
kind: aquatic
model: ../models/kong7.yaml
duration: 6
output_rate: 200
figures:
  stick: Kong et al. (2010) Fig. 9(a)
  joints: Kong et al. (2010) Fig. 9(b)
  likelihoods: Kong et al. (2010) Fig. 9(c)
  torques: Kong et al. (2010) Fig. 9(d)–(f)
  contacts: synthetic input, cf. Fig. 10(b)
aquatic:
  motion: { kind: sit_stand_sit, rise: [0.5, 2.3], sit: [3.5, 5.5] }
  immersion: 0.5
  drag: [exact, published]
  pelvis: stance_legs
