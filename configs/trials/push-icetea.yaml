# Push the ice tea box to the paper's goal (Sec. VII, Fig. 11a: goal (0.7, -0.12) m in the
# robot frame; the robot's base is at the table frame's origin, so the numbers carry over).
name: push-icetea
task: push
object: ../objects/icetea.yaml
robot: ../robots/rosie.yaml
belief: nominal                        # the object config's values
table: {min: [0.0, -0.6], max: [1.2, 0.6]}   # m
start: [0.55, 0.05, 0.0]               # object pose: x (m), y (m), theta (rad)
goal: [0.70, -0.12, 0.0]
seed: 0
time_limit: 120.0                      # s of simulated time
sim: {rate: 600, support_grid: [8, 8]} # Hz; support points along x and y
controller: {s1: 830, s2: 45, b: 1.5, speed: 0.015}   # eq. (23) gains; v_ref (m/s)
predictor: {type: fused}
