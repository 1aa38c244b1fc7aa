# The exponent accuracy benchmark (make bench-accuracy-exponents, bench/accuracy_exponents.sh):
# the paper's physics on 16 samples of 2 500 grains, the samples shared by every setting;
# this file is the reference setting (Gear, c = 0.1), acc-INTEGRATOR-C.mk the others (they
# include this one). Figures under $(OUT_ROOT)/acc-gear-0.1/figures.
include studies/paper.mk
P_NSAMP := 16             # samples
P_N := 2500               # grains per sample
P_BIG_N :=                # no large sample
P_BIG_MAP_LEVEL := 4      # s01's maps
P_MAP_LEVEL := 4          # ensemble maps
P_EPS := 0.013            # pass 1 loads each sample to this eps1
P_PREP_METHOD := md       # damped-dynamics preparation
P_INTEGRATOR := gear      # the setting: integrator
P_DT := 0.1               #   and time-step factor
P_RATTLERS := keep        # the method's own choice
P_SAMPLE_DIR := acc-samples  # every setting's samples: $(OUT_ROOT)/acc-samples
P_FIG_UNDER := out        # figures in $(OUT_ROOT)/NAME/figures
