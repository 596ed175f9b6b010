# Kamnik & Bajd (2007), the PDRAMA filter (SEEDS S24–S35): the planar balance of the
# head–arms–trunk (HAT) in the sagittal plane, whose extended Kalman filter estimates the
# support force the robot must supply at the hip. y is horizontal (anteroposterior), z
# vertical (up), moments about x (E24). Discrete at the robot's 2 kHz (E27, S34).
#
# The paper's eqs. 15 and 16 are garbled; these are SEEDS' readings:
# - f (S34): rows 3–7 are eqs. 14, 12, 13 solved for φ̈, A_y, A_z, f_y,robo, f_z,robo;
#   the missing A_y row is restored from eq. 12; the angle and rate rows integrate
#   (`kinematic_rows = 1`, recommended) or hold them as printed (`kinematic_rows = 0`).
# - h (S35): the gyro, the accelerometers as the COM acceleration in the HAT frame
#   (a = Rᵀ A, no gravity or lever-arm term: E30), the shoulder and hip loads from eqs.
#   12–13, their moments from eq. 14.
# - Rows 6–7 set the robot force from this period's loads (`force_rows = 1`, S34); the
#   random-walk alternative (`force_rows = 0`, ours) leaves it to the measurement rows,
#   so the filter's gain, not one period, sets how fast the estimate moves (README).
# - The measured shoulder and hip loads are the inputs u inside f and h (E29); the
#   robot force acts at its own point r_robo in eq. 14 (E31), here at the hip (S39).
# - Moments use r × F (E25) through M_P(φ) = (r_y cos φ − r_z sin φ) f_z − (r_y sin φ +
#   r_z cos φ) f_y, verified symbolically to equal eq. 14 as printed.
#
# The body numbers are subject MT's HAT as the simulation's plant has it (S37: de Leva
# scaled to 171 cm, 75 kg), read from the link model by name, so the filter and the
# plant agree. Kamnik's y is the model's x (forward), his z its z; his i_x is the HAT's
# inertia about the mediolateral axis (y in the model). Point a real filter's
# `link_model:` at the patient's own model.
name: pdrama
kind: discrete
period: 0.0005
states: [phi, phi_d, phi_dd, a_y, a_z, f_y_robo, f_z_robo]
inputs: [f_y_hip, f_z_hip, f_y_sh, f_z_sh, m_x_hip, m_x_sh]
measurements: [gyro, acc_y, acc_z, f_y_sh, f_z_sh, f_y_hip, f_z_hip, m_x_sh, m_x_hip]
link_model: { model: ../models/kamnik3.yaml }
parameters:
  m_hat: hat.mass                  # kg
  i_x: hat.inertia.yy              # kg·m², about the mediolateral axis through the HAT COM
  g: 9.81                          # m/s²
  r_y_hip: hat.from_com.x          # m, HAT frame, from the HAT COM: the hip is the HAT's origin
  r_z_hip: hat.from_com.z
  r_y_sh: shoulders.from_com.x
  r_z_sh: shoulders.from_com.z
  r_y_robo: hat.from_com.x         # the robot pushes at the hip (S39)
  r_z_robo: hat.from_com.z
  kinematic_rows: 1    # 1: integrate φ and φ̇ (recommended); 0: the printed f1 = φ, f2 = φ̇
  force_rows: 1        # 1: S34's rows 6–7 (the force from eqs. 12–13); 0: a random walk (ours)
runtime_parameters: [kinematic_rows, force_rows]
definitions:
  # The moment about x of each load about the HAT COM (S33).
  m_hip: (r_y_hip * cos(phi) - r_z_hip * sin(phi)) * f_z_hip - (r_y_hip * sin(phi) + r_z_hip * cos(phi)) * f_y_hip
  m_sh: (r_y_sh * cos(phi) - r_z_sh * sin(phi)) * f_z_sh - (r_y_sh * sin(phi) + r_z_sh * cos(phi)) * f_y_sh
  m_robo: (r_y_robo * cos(phi) - r_z_robo * sin(phi)) * f_z_robo - (r_y_robo * sin(phi) + r_z_robo * cos(phi)) * f_y_robo
dynamics:
  phi: phi + kinematic_rows * (dt * phi_d + 0.5 * dt^2 * phi_dd)
  phi_d: phi_d + kinematic_rows * dt * phi_dd
  phi_dd: (m_x_hip + m_x_sh + m_hip + m_sh + m_robo) / i_x
  a_y: (f_y_hip + f_y_sh + f_y_robo) / m_hat
  a_z: (f_z_hip + f_z_robo + f_z_sh - g * m_hat) / m_hat
  f_y_robo: force_rows * (m_hat * a_y - f_y_hip - f_y_sh) + (1 - force_rows) * f_y_robo
  f_z_robo: force_rows * (m_hat * g + m_hat * a_z - f_z_hip - f_z_sh) + (1 - force_rows) * f_z_robo
measurement:
  gyro: phi_d
  acc_y: a_y * cos(phi) + a_z * sin(phi)
  acc_z: -a_y * sin(phi) + a_z * cos(phi)
  f_y_sh: a_y * m_hat - f_y_robo - f_y_hip
  f_z_sh: m_hat * g + a_z * m_hat - f_z_robo - f_z_hip
  f_y_hip: a_y * m_hat - f_y_sh - f_y_robo
  f_z_hip: m_hat * g + a_z * m_hat - f_z_sh - f_z_robo
  m_x_sh: i_x * phi_dd - m_x_hip - m_hip - m_sh - m_robo
  m_x_hip: i_x * phi_dd - m_x_sh - m_hip - m_sh - m_robo
