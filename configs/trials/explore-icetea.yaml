# Explore the ice tea box: weight, table and finger friction (Sec. V, Fig. 5, Table I).
name: explore-icetea
task: explore
object: ../objects/icetea.yaml
robot: ../robots/rosie.yaml
start: [0.60, 0.0, 0.0]
seed: 0
time_limit: 120.0                      # s
repetitions: 10                        # as in the paper
