# The shipped prediction (predict-icetea.yaml) with a predictor of one's own: the camera poses
# extrapolated at constant velocity (constant_velocity.py beside this file), no model of pushing
# (docs/plugins.md#a-predictor).
name: predict-constant-velocity
task: predict
object: ../objects/icetea.yaml
robot: ../robots/rosie.yaml
belief: nominal
start: [0.55, 0.05, 0.0]
seed: 0
time_limit: 30.0                       # s
finger_path:                           # from the arm's home fingertip position (0.449, -0.299)
  - {to: [0.47, 0.06], speed: 0.05}    # m, m/s: behind the box's -x face, not touching it
  - {to: [0.64, 0.06], speed: 0.02}    # push through, 1 cm left of the centre line
predictor: {type: "constant_velocity:ConstantVelocity"}
