# Three-segment sagittal model of Kamnik & Bajd (2007, §4.2, Fig. 4; SEEDS S37, E38):
# both shanks, both thighs and the head, arms and trunk (HAT), pinned at the ankle (the
# feet fixed to the ground), for subject MT (171 cm, 75 kg), de Leva's (1996) tables
# scaled to her height and mass (the paper's anthropometry; its numbers are not given).
#
# Zero pose: standing upright, z up, x forward, y left; every joint turns about +y, so a
# positive angle tilts the segment above it forward. Kamnik's frame has y forward, z up
# and x = y × z to the right, so his trunk angle is φ = −(ankle + knee + hip) and his
# moments about x are minus ours about y (the simulator maps them, README).
name: kamnik3
patient: ../patients/kamnik_mt.yaml
anthropometry: { table: de_leva_1996, method: regression }
gravity: [0, 0, -9.81]
links:
  - name: shank                      # both shanks together
    joint:
      name: ankle
      type: revolute
      origin: { xyz: [0, 0, 0] }
      axis: [0, 1, 0]
    segments:
      - { name: shank, side: both, proximal: [0, 0, shank.length], axis: [0, 0, -1] }

  - name: thigh                      # both thighs together
    parent: shank
    joint:
      name: knee
      type: revolute
      origin: { xyz: [0, 0, shank.length] }
      axis: [0, 1, 0]
    segments:
      - { name: thigh, side: both, proximal: [0, 0, thigh.length], axis: [0, 0, -1] }

  - name: hat                        # head, arms and trunk; its origin is the hip joint
    parent: thigh
    joint:
      name: hip
      type: revolute
      origin: { xyz: [0, 0, thigh.length] }
      axis: [0, 1, 0]
    segments:
      - { name: hat, axis: [0, 0, 1] }

# The shoulder joint, where the arms' loads act (S38); the hip is the HAT's origin.
frames:
  - { name: shoulders, link: hat, xyz: [0, 0, hip_to_shoulder] }
jacobians: [shoulders, hat]
