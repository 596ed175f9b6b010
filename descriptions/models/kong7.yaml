# Seven-segment planar body of Kong et al. (2010, Fig. 1; SEEDS S1): the head, arms and
# trunk (HAT) lumped, two thighs, two shanks, two feet, moving in the sagittal plane.
# Sized from the patient (default: a 75 kg, 175 cm man; Kong's subject was "a healthy
# male" of unstated size, SEEDS E23): Winter's table with Hanavan's solids.
#
# Zero pose: standing upright, z up, x forward, y left; the HAT frame sits midway
# between the hip joint centres and is fixed in the world (the full model is a tree for
# kinematics and stick figures; the water acts on the sub-models below).
#
# Joint angles are relative and positive in flexion, as an exoskeleton's encoders give
# them: hip flexion (thigh forward) about −y, knee flexion (shank backward) about +y,
# ankle dorsiflexion (toes up) about −y. A torque with the sign of an angle moves the
# joint that way, so a knee-extension torque is negative (as in Kong's Figs. 9 and 11).
# How Kong's absolute angles, row orders and signs map onto these: README, "Aquatic
# therapy", Conventions.
name: kong7
patient: ../patients/adult_male.yaml
anthropometry: { table: winter_2009, method: hanavan }
gravity: [0, 0, -9.81]
links:
  - name: hat
    joint: { name: hat_fixed, type: fixed, origin: { xyz: [0, 0, 0] } }
    segments:
      - { name: hat, axis: [0, 0, 1] }

  - name: thigh_left
    parent: hat
    joint:
      name: hip_left
      type: revolute
      origin: { xyz: [0, 0.5 * hip_width, 0] }
      axis: [0, -1, 0]
    segments:
      - { name: thigh, side: left, axis: [0, 0, -1] }

  - name: shank_left
    parent: thigh_left
    joint:
      name: knee_left
      type: revolute
      origin: { xyz: [0, 0, -thigh.length] }
      axis: [0, 1, 0]
    segments:
      - { name: shank, side: left, axis: [0, 0, -1] }

  - name: foot_left
    parent: shank_left
    joint:
      name: ankle_left
      type: revolute
      origin: { xyz: [0, 0, -shank.length] }
      axis: [0, -1, 0]
    segments:                        # from the heel, behind and below the ankle, to the toes
      - { name: foot, side: left, proximal: [-heel_to_ankle, 0, -0.5 * ankle_height], axis: [1, 0, 0] }

  - name: thigh_right
    parent: hat
    joint:
      name: hip_right
      type: revolute
      origin: { xyz: [0, -0.5 * hip_width, 0] }
      axis: [0, -1, 0]
    segments:
      - { name: thigh, side: right, axis: [0, 0, -1] }

  - name: shank_right
    parent: thigh_right
    joint:
      name: knee_right
      type: revolute
      origin: { xyz: [0, 0, -thigh.length] }
      axis: [0, 1, 0]
    segments:
      - { name: shank, side: right, axis: [0, 0, -1] }

  - name: foot_right
    parent: shank_right
    joint:
      name: ankle_right
      type: revolute
      origin: { xyz: [0, 0, -shank.length] }
      axis: [0, -1, 0]
    segments:
      - { name: foot, side: right, proximal: [-heel_to_ankle, 0, -0.5 * ankle_height], axis: [1, 0, 0] }

# Water at 30 °C (Kong eqs. 1, 4; E9: the viscosity is kinematic). Volumes from the
# masses at Kong's body density, so that buoyancy is ρ_w/ρ_b = 0.95648 of the weight
# (`volume: solids` takes each solid's own volume instead). Drag coefficient 0.2 on
# every segment (Kong eq. 5), widths from the segments' solids.
hydrodynamics:
  water_density: 995.7
  kinematic_viscosity: 8.009e-7
  volume: density
  body_density: 1041
  drag_coefficient: 0.2
  # Kong's two sub-models per leg (S2), derived from the tree above: the swing leg hangs
  # from the hip, its pelvis moving in the plane (E7, E18); the stance leg stands on its
  # foot, flat on level ground, and carries the HAT (the other leg left out, E16).
  sub_models:
    swing_left: { base: hat, tip: foot_left, base_motion: planar }
    stance_left: { base: foot_left, tip: hat }
    swing_right: { base: hat, tip: foot_right, base_motion: planar }
    stance_right: { base: foot_right, tip: hat }
