# The end-to-end test (tests/pipeline_test.sh, make pipe-test): two 300-grain samples,
# seconds, not physics. Keys: studies/paper.mk.

# --- ensemble -------------------------------------------------------------------
P_NSAMP := 2              # samples s01..sNN
P_N := 300                # grains per sample
P_SEED0 := 1000           # sample k is prepared with seed P_SEED0 + k
P_BIG_N :=                # no large sample: s01 plays its part
P_BIG_SEED := 4500        # (unused)

# --- preparation (gran-prepare) ---------------------------------------------------
P_PREP_METHOD :=          # md or fire (empty: gran-prepare's, md)
P_D_MAX :=                # size ratio D_max / D_min (empty: gran-prepare's, 3)
P_KN_LEVEL :=             # k_n / sigma3 (empty: the tools', 1000)

# --- loading (gran-biaxial) -------------------------------------------------------
P_I := 4e-4               # inertial number
P_MU :=                   # friction coefficient (empty: gran-biaxial's, 1)
P_DAMPING :=              # per-pair or rate (empty: gran-biaxial's, per-pair)
P_INTEGRATOR :=           # gear or verlet (empty: gran-biaxial's, gear)
P_DT :=                   # time-step factor c (empty: the integrator's, 0.1 for gear)
P_EPS := 0.02             # pass 1 loads each sample to this eps1
P_CURVE_EVERY := 5e-4     # curve output interval in eps1
P_CKPT_EVERY := 4e-3      # kept-checkpoint interval above P_KEEP_UNTIL
P_KEEP_UNTIL := 0.01      # checkpoints every P_KEEP_EVERY up to this eps1
P_KEEP_EVERY := 1e-3      #
P_THREADS := 1            # threads per DEM job

# --- stages and windows -----------------------------------------------------------
P_SMOOTH := 1e-3          # half width (eps1) of the running mean that finds the maxima
P_DIV_DELTAS := 0.8 0.5 0.2 0         # divergence stages eps1 = eps_cv (1 - D); 0: eps_cv itself
P_SHEAR_DELTAS := 0.8 0.5 0.3 0.15 0  # shear stages eps1 = eps_peak (1 - D)
P_SMALL_W := 5e-6         # the small strain window
P_BIG_W := 2.4e-3         # the large window
P_FIG7_WINDOWS := 5e-6 1e-4 2.4e-3  # the window-size study at eps_cs
P_FIG3_EPS := 2e-3        # fig3's window on the shipped 2 500-grain sample
P_FIG3_W := 1e-3          #

# --- analysis ---------------------------------------------------------------------
P_MAP_LEVEL := 3          # coarse-graining level of the ensemble maps
P_BIG_MAP_LEVEL := 3      # level of fig2's maps
P_RATTLERS := keep        # gran-grad --rattlers
P_RATTLER_MIN := 2        # gran-grad --rattler-min-contacts
P_NSHUFFLES := 8          # shuffles per window of the null test
P_SHUFFLE_SEED := 77      # their seed
P_BOOT := 200             # bootstrap replicates over samples
P_BOOT_MIN := 5           # used from this many samples on (2 samples: the curvature rule)
P_BAND_MIN_W := 5e-5       # band_crossover_over_Dmax: the crossovers of the P_FIG7_WINDOWS curves from this window on (empty: not measured)
P_BAND_DELTAS := 0.35       # band stages eps1 = eps_peak (1 - D) of the band crossover, beside eps_cs (empty: eps_cs alone)
P_BAND_CELL := 1          # band maps at a fixed physical resolution: cell edge at least this many D_max (empty: one level finer than the map level)
P_ONSET_FRACTION :=       # gran-crossover --onset-fraction, the plateau onset's band (empty: the tool's, 0.1)
P_SUCCESSIVE := 2           # successive windows of P_SMALL_W per divergence stage, from one resume (1: none; pipelines/windows.sh)
P_METHOD_DELTA := 0.6       # the collapses again over the stages Delta <= this alone (empty: none)

# --- where things go --------------------------------------------------------------
P_SAMPLE_DIR :=           # prepared samples, under OUT_ROOT (empty: NAME/samples)
P_RUN_DIR :=              # pass-1 runs, under OUT_ROOT (empty: NAME/run)
P_FIG_UNDER := figures    # figures: FIG_ROOT/NAME (figures) or OUT_ROOT/NAME/figures (out)
