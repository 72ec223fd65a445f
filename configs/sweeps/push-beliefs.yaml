# Push success against a wrong belief: the robot believes m_max / f_max (the turning resistance
# that shapes the motion, paper eq. 2) off by a factor of 1/3 to 3, the rest nominal. The ice tea
# box from the demo's start to goals 10-25 cm away in any direction, turned by up to +-45 deg
# (redrawn until the arm can push the box there); every belief pushes to the same goals.
# `make sweep-beliefs` runs it.
base: ../trials/push-icetea.yaml
trials: 8
seed: 0
resample: {reachable: [goal]}
vary:
  belief:
    grid: [{m_max_scale: 0.333}, {m_max_scale: 0.5}, {m_max_scale: 0.707}, nominal,
           {m_max_scale: 1.41}, {m_max_scale: 2.0}, {m_max_scale: 3.0}]
  goal:
    relative:
      to: start                                            # the base trial's start
      distance: [0.10, 0.25]                               # m
      heading: [-3.141592653589793, 3.141592653589793]     # rad, table frame
      turn: [-0.7853981633974483, 0.7853981633974483]      # rad: +-45 deg
