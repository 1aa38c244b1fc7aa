# sys: the paper's physics on 16 samples, the base of make systematics, sweep and fss
# (pipelines/studies.mk). It keeps the method's rattler choice as the systematics
# baseline; its own figures stay under $(OUT_ROOT)/sys/figures.
include studies/paper.mk
P_NSAMP := 16             # samples
P_BIG_N :=                # no large sample: s01 plays its part
P_BIG_MAP_LEVEL := 5      # s01's maps at the ensemble's level
P_RATTLERS := keep        # the method's own choice (the systematics vary it)
P_FIG_UNDER := out        # figures in $(OUT_ROOT)/sys/figures
P_BAND_DELTAS :=          # the band crossover at eps_cs alone (its variants need no more windows)
P_SAMPLE_DIR := paper/samples  # the paper study's first 16 samples and their pass-1 runs: the same
P_RUN_DIR := paper/run         #   preparation and loading, so shared rather than run twice
