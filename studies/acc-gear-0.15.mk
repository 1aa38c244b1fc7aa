# The accuracy benchmark at gear, c = 0.15 (studies/acc-gear-0.1.mk).
include studies/acc-gear-0.1.mk
P_INTEGRATOR := gear
P_DT := 0.15
