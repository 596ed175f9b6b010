# Kong et al. (2010), Fig. 11 (SEEDS SC3): walking, β_b = 0.3, both sub-models blended by
# the right foot's stance and swing likelihoods, actuators compensated. Synthetic gait
# (ours): standing in double support for 1 s, 8 s of walking at 2 s per cycle (a slow
# walk, as in a pool and in SUBAR's walker; easing in and out, 3.5 cycles), standing. Expected: smooth likelihoods;
# the knee's buoyant torque larger in stance than in swing and extending in stance; the
# drag opposing the motion and growing with speed; the published drag law (E2) adding
# energy where the normal velocity is negative, the exact one never.
name: kong_sc03_walking
title: Kong et al. (2010) SC3, walking
kind: aquatic
model: ../models/kong7.yaml
duration: 10
output_rate: 200
figures:
  stick: Kong et al. (2010) Fig. 11(a)
  contacts: Kong et al. (2010) Fig. 11(b)
  likelihoods: Kong et al. (2010) Fig. 11(c)
  knee: Kong et al. (2010) Fig. 11(d)
  control: Kong et al. (2010) Fig. 11(e)
  joints: synthetic input, cf. Fig. 11(a)
  torques: Kong et al. (2010) Fig. 11(d), all joints
aquatic:
  motion: { kind: walking, start: 1.0, cycles: 4, cycle: 2.0 }
  immersion: 0.3
  drag: [exact, published]
  pelvis: stance_legs
  actuator: { torque_constant: 1.0, coulomb: 1.5, viscous: 0.8, inertia: 0.05, sign_width: 0.05 }
