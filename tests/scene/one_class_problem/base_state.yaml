# The problem of one_class_problem_test.cpp: the forcing makes u = 1/4 - Y^2 (w = 4 u).
scene: base_state
problem: drift_channel
state: {r: 5}
discretization: {N: 16}
