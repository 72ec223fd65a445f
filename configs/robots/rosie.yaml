# A planar three-link arm standing at the table's near edge, facing +x.
# Its fingertip reaches every point of the 0.4 x 0.6 m patch x in [0.40, 0.80], y in [-0.30, 0.30]
# (table frame) with all joints inside their limits (checked by tests/config/test_shipped.py).
name: rosie-arm
arm:
  base: [0.0, 0.0, 0.0]                                   # pose in the table frame: x, y (m), theta (rad)
  links: [0.45, 0.40, 0.15]                               # link lengths (m)
  joint_limits: [[-2.9, 2.9], [-2.6, 2.6], [-2.6, 2.6]]   # rad
  joint_speed_limits: [1.5, 1.5, 2.0]                     # rad/s
  home: [-1.64, 1.70, 0.94]                               # rad: fingertip at (0.449, -0.299) m
finger: {radius: 0.008, stiffness: 400.0, damping: 15.0}  # m, N/m, N s/m (Cartesian impedance)
sensors:
  fingertip: {rate: 120, force_noise: 0.02, position_noise: 0.0002}   # Hz, N, m (std)
  camera: {rate: 15, position_noise: 0.002, angle_noise: 0.01, latency: 0.03, dropout: 0.0, bias: [0.0, 0.0, 0.0]}
  # camera: Hz, m, rad (std), s, probability, [m, m, rad]
