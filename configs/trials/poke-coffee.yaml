# A scripted push of the coffee package through its centre, poked sideways halfway (like the
# human poke of the paper's Fig. 11d). `pushcli simulate` runs it; the log shows the box turn.
name: poke-coffee
task: predict
object: ../objects/coffee.yaml
robot: ../robots/rosie.yaml
start: [0.58, 0.0, 0.0]                # m, m, rad
seed: 0
time_limit: 30.0                       # s
perturbations:
  - {time: 9.0, impulse: [0.0, 0.04], point: [0.02, 0.0]}   # N s (table frame) at a point of the box (m)
finger_path:                           # from the arm's home fingertip position (0.449, -0.299)
  - {to: [0.53, 0.0], speed: 0.05}     # behind the -x face (at x = 0.549), not touching it
  - {to: [0.66, 0.0], speed: 0.02}     # push through the centre
predictor: {type: paper}
