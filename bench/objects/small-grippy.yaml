# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: small-grippy
shape: {type: rectangle, size: [0.07, 0.07]}
height: 0.08
mass: 0.12
friction:
  table: {static: 0.9, kinetic: 0.8}
  finger: {static: 0.9, kinetic: 0.75}
