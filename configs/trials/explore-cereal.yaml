# Explore the cereal box (paper Table I): weight, table and finger friction.
name: explore-cereal
task: explore
object: ../objects/cereal.yaml
robot: ../robots/rosie.yaml
start: [0.60, 0.0, 0.0]
seed: 0
time_limit: 120.0                      # s
repetitions: 10                        # as in the paper
