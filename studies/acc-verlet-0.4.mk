# The accuracy benchmark at verlet, c = 0.4 (studies/acc-gear-0.1.mk).
include studies/acc-gear-0.1.mk
P_INTEGRATOR := verlet
P_DT := 0.4
