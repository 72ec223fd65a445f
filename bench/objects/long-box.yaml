# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: long-box
shape: {type: rectangle, size: [0.15, 0.06]}
height: 0.1
mass: 1.2
friction:
  table: {static: 0.3, kinetic: 0.22}
  finger: {static: 1.0, kinetic: 0.8}
