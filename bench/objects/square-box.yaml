# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: square-box
shape: {type: rectangle, size: [0.1, 0.1]}
height: 0.1
mass: 0.25
friction:
  table: {static: 0.6, kinetic: 0.55}
  finger: {static: 0.3, kinetic: 0.28}
