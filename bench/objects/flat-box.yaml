# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: flat-box
shape: {type: rectangle, size: [0.12, 0.08]}
height: 0.05
mass: 0.6
friction:
  table: {static: 0.4, kinetic: 0.33}
  finger: {static: 0.8, kinetic: 0.6}
