# The shipped push (push-icetea.yaml) with a feedback law of one's own in place of eq. 23: the
# proportional law of proportional_law.py beside this file (docs/plugins.md#a-controller-law).
name: push-proportional
task: push
object: ../objects/icetea.yaml
robot: ../robots/rosie.yaml
belief: nominal
start: [0.55, 0.05, 0.0]               # object pose: x (m), y (m), theta (rad)
goal: [0.70, -0.12, 0.0]
seed: 0
time_limit: 120.0                      # s of simulated time
controller: {law: "proportional_law:ProportionalLaw", speed: 0.015}   # v_ref (m/s)
predictor: {type: fused}
