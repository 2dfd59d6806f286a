# The test problem of own_problem_test.cpp (u = 0, w = 0: the base state of a linear problem).
scene: base_state
problem: swift_hohenberg_channel
state: {r: 5}
discretization: {N: 16}
