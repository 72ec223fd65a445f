# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object. Light, with
# a grippy finger: near the sensing limits (a small break-away force, a finger friction near 0.8).
name: light-square
shape: {type: rectangle, size: [0.07, 0.07]}
height: 0.06
mass: 0.15
friction:
  table: {static: 0.21, kinetic: 0.16}
  finger: {static: 0.80, kinetic: 0.70}
